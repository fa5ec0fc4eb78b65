// The pooled, shrunk packing-scatter covariance and its effective degrees of freedom
// (infer/packing_scatter.hpp).
#include "swelldem/infer/packing_scatter.hpp"

#include <algorithm>
#include <map>
#include <set>

#include <Eigen/QR>

#include "swelldem/error.hpp"

namespace swelldem::infer {
namespace {

// Each row minus the mean of its group's rows; rows of single-member groups are dropped. `kept`:
// the source row of each residual.
Eigen::MatrixXd group_residuals(const Eigen::MatrixXd& curves, const std::vector<int>& group, int& groups,
                                std::vector<Eigen::Index>& kept) {
  std::map<int, std::vector<Eigen::Index>> rows;
  for (Eigen::Index r = 0; r < curves.rows(); ++r) rows[group[static_cast<std::size_t>(r)]].push_back(r);
  std::vector<Eigen::RowVectorXd> out;
  groups = 0;
  kept.clear();
  for (const auto& [g, members] : rows) {
    if (members.size() < 2) continue;
    ++groups;
    Eigen::RowVectorXd mean = Eigen::RowVectorXd::Zero(curves.cols());
    for (auto r : members) mean += curves.row(r);
    mean /= static_cast<double>(members.size());
    for (auto r : members) {
      out.push_back(curves.row(r) - mean);
      kept.push_back(r);
    }
  }
  Eigen::MatrixXd res(static_cast<Eigen::Index>(out.size()), curves.cols());
  for (std::size_t i = 0; i < out.size(); ++i) res.row(static_cast<Eigen::Index>(i)) = out[i];
  return res;
}

// The indicator columns of the kept rows' groups, then of their packings.
Eigen::MatrixXd two_way_design(const std::vector<int>& group, const std::vector<int>& packing,
                               const std::vector<Eigen::Index>& kept) {
  std::map<int, Eigen::Index> g_col, p_col;
  for (auto r : kept) g_col.emplace(group[static_cast<std::size_t>(r)], 0);
  for (auto r : kept) p_col.emplace(packing[static_cast<std::size_t>(r)], 0);
  Eigen::Index next = 0;
  for (auto& [g, col] : g_col) col = next++;
  for (auto& [p, col] : p_col) col = next++;
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(kept.size()), next);
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const auto r = static_cast<std::size_t>(kept[i]);
    x(static_cast<Eigen::Index>(i), g_col.at(group[r])) = 1.0;
    x(static_cast<Eigen::Index>(i), p_col.at(packing[r])) = 1.0;
  }
  return x;
}

// The split of the residuals' sum of squares into the packings' shared effect and the rest, and
// the Satterthwaite degrees of freedom of their pooled mean square.
void count_degrees_of_freedom(const Eigen::MatrixXd& w, const Eigen::MatrixXd& x, int groups, PackingScatter& out) {
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(x);
  const auto rank = static_cast<int>(qr.rank());
  const Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(x.rows(), rank);
  const double total = w.squaredNorm();
  const double rest = (w - q * (q.transpose() * w)).squaredNorm();
  out.shared_dof = rank - groups;
  const int rest_dof = out.residuals - rank;
  out.shared_fraction = total > 0 ? std::clamp((total - rest) / total, 0.0, 1.0) : 0.0;
  const double shared = out.shared_fraction * total, other = total - shared;
  double den = 0.0;
  if (out.shared_dof > 0) den += shared * shared / out.shared_dof;
  if (rest_dof > 0) den += other * other / rest_dof;
  out.dof = den > 0 ? total * total / den : static_cast<double>(out.residual_dof);
}

}  // namespace

PackingScatter packing_scatter(const Eigen::MatrixXd& curves, const std::vector<int>& group,
                               const std::vector<int>& packing) {
  int groups = 0;
  std::vector<Eigen::Index> kept;
  const Eigen::MatrixXd w = group_residuals(curves, group, groups, kept);
  if (groups == 0) throw NumericalError("packing scatter: no parameter point has two complete member runs");
  PackingScatter out;
  out.residuals = static_cast<int>(w.rows());
  out.residual_dof = out.residuals - groups;
  std::set<int> distinct;
  for (auto r : kept) distinct.insert(packing[static_cast<std::size_t>(r)]);
  out.packings = static_cast<int>(distinct.size());
  count_degrees_of_freedom(w, two_way_design(group, packing, kept), groups, out);
  const double n = out.residuals, dof = out.residual_dof;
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
