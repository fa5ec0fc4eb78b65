// The pooled, shrunk packing-scatter covariance (infer/packing_scatter.hpp).
#include "swelldem/infer/packing_scatter.hpp"

#include <algorithm>
#include <map>

#include "swelldem/error.hpp"

namespace swelldem::infer {
namespace {

// Each row minus the mean of its group's rows; rows of single-member groups are dropped.
Eigen::MatrixXd group_residuals(const Eigen::MatrixXd& curves, const std::vector<int>& group, int& groups) {
  std::map<int, std::vector<Eigen::Index>> rows;
  for (Eigen::Index r = 0; r < curves.rows(); ++r) rows[group[static_cast<std::size_t>(r)]].push_back(r);
  std::vector<Eigen::RowVectorXd> out;
  groups = 0;
  for (const auto& [g, members] : rows) {
    if (members.size() < 2) continue;
    ++groups;
    Eigen::RowVectorXd mean = Eigen::RowVectorXd::Zero(curves.cols());
    for (auto r : members) mean += curves.row(r);
    mean /= static_cast<double>(members.size());
    for (auto r : members) out.push_back(curves.row(r) - mean);
  }
  Eigen::MatrixXd res(static_cast<Eigen::Index>(out.size()), curves.cols());
  for (std::size_t i = 0; i < out.size(); ++i) res.row(static_cast<Eigen::Index>(i)) = out[i];
  return res;
}

}  // namespace

PackingScatter packing_scatter(const Eigen::MatrixXd& curves, const std::vector<int>& group) {
  int groups = 0;
  const Eigen::MatrixXd w = group_residuals(curves, group, groups);
  if (groups == 0) throw NumericalError("packing scatter: no parameter point has two complete member runs");
  PackingScatter out;
  out.residuals = static_cast<int>(w.rows());
  out.dof = out.residuals - groups;
  const double n = out.residuals, dof = out.dof;
  const Eigen::MatrixXd s = w.transpose() * w / dof;
  // Schäfer–Strimmer: the variance of each off-diagonal entry from the products w_ki w_kj.
  double num = 0.0, den = 0.0;
  const Eigen::Index g = w.cols();
  for (Eigen::Index i = 0; i < g; ++i)
    for (Eigen::Index j = 0; j < g; ++j) {
      if (i == j) continue;
      const Eigen::ArrayXd prod = w.col(i).array() * w.col(j).array();
      const double mean = prod.sum() / n;
      num += n / ((n - 1.0) * (n - 1.0) * (n - 1.0)) * (prod - mean).square().sum();
      den += s(i, j) * s(i, j);
    }
  out.shrinkage = den > 0 ? std::clamp(num / den, 0.0, 1.0) : 1.0;
  out.covariance = (1.0 - out.shrinkage) * s;
  out.covariance.diagonal() = s.diagonal();
  return out;
}

}  // namespace swelldem::infer
