// A measured curve's likelihood as one draw around the ensemble mean (infer/curve_likelihood.hpp).
#include "swelldem/infer/curve_likelihood.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Cholesky>
#include <fmt/format.h>

#include "swelldem/error.hpp"
#include "swelldem/material.hpp"

namespace swelldem::infer {

CurveLikelihood::CurveLikelihood(MeasuredCurve measured, std::vector<double> grid, double x_max, double noise_sd)
    : measured_(std::move(measured)), grid_(std::move(grid)), x_max_(x_max), noise_sd_(noise_sd) {
  if (grid_.size() < 2 || !std::is_sorted(grid_.begin(), grid_.end()))
    throw InputError("curve likelihood: the model grid needs at least two increasing x values");
  if (!(noise_sd_ >= 0)) throw InputError(fmt::format("--noise-sd must be >= 0, got {}", noise_sd_));
  d_ = Eigen::Map<const Eigen::VectorXd>(measured_.dh_h0.data(), static_cast<Eigen::Index>(measured_.dh_h0.size()));
}

std::vector<double> CurveLikelihood::measured_x(double tau) const {
  if (!measured_.has_time) return measured_.x;
  const GrowthLaw growth(x_max_, tau);
  std::vector<double> x;
  for (double t : measured_.time) x.push_back(growth.x(t));  // eq. 3
  return x;
}

Eigen::MatrixXd CurveLikelihood::interpolation(const std::vector<double>& x) const {
  const auto g = static_cast<Eigen::Index>(grid_.size());
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(x.size()), g);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    if (x[i] <= grid_.front()) {
      w(r, 0) = 1.0;
      continue;
    }
    if (x[i] >= grid_.back()) {
      w(r, g - 1) = 1.0;
      continue;
    }
    const auto hi = static_cast<Eigen::Index>(std::upper_bound(grid_.begin(), grid_.end(), x[i]) - grid_.begin());
    const double a = (x[i] - grid_[static_cast<std::size_t>(hi - 1)]) /
                     (grid_[static_cast<std::size_t>(hi)] - grid_[static_cast<std::size_t>(hi - 1)]);
    w(r, hi - 1) = 1.0 - a;
    w(r, hi) = a;
  }
  return w;
}

Eigen::MatrixXd CurveLikelihood::between_grid_points(const std::vector<double>& x, const Eigen::MatrixXd& cov) const {
  const auto n = static_cast<Eigen::Index>(x.size());
  std::vector<Eigen::Index> interval(x.size(), -1);  // -1: on a grid point or beyond the grid
  std::vector<double> a(x.size(), 0.0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i] <= grid_.front() || x[i] >= grid_.back()) continue;
    const auto hi = static_cast<std::size_t>(std::upper_bound(grid_.begin(), grid_.end(), x[i]) - grid_.begin());
    interval[i] = static_cast<Eigen::Index>(hi - 1);
    a[i] = (x[i] - grid_[hi - 1]) / (grid_[hi] - grid_[hi - 1]);
  }
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index k = interval[static_cast<std::size_t>(i)];
    if (k < 0) continue;
    const double s2 = std::max(0.0, cov(k, k) + cov(k + 1, k + 1) - 2.0 * cov(k, k + 1));
    for (Eigen::Index j = 0; j < n; ++j) {
      if (interval[static_cast<std::size_t>(j)] != k) continue;
      const double lo = std::min(a[static_cast<std::size_t>(i)], a[static_cast<std::size_t>(j)]);
      const double hi = std::max(a[static_cast<std::size_t>(i)], a[static_cast<std::size_t>(j)]);
      b(i, j) = lo * (1.0 - hi) * s2;
    }
  }
  return b;
}

double CurveLikelihood::log_density(const CurvePrediction& p, double tau) const {
  const std::vector<double> x = measured_x(tau);
  const Eigen::MatrixXd w = interpolation(x);
  Eigen::MatrixXd c = w * p.covariance * w.transpose() + between_grid_points(x, p.covariance);
  c.diagonal().array() += noise_sd_ * noise_sd_ + kNoiseFloor * kNoiseFloor;
  const Eigen::LLT<Eigen::MatrixXd> llt(c);
  if (llt.info() != Eigen::Success) return -std::numeric_limits<double>::infinity();
  const Eigen::VectorXd r = d_ - w * p.mean;
  const Eigen::VectorXd y = llt.matrixL().solve(r);
  const double log_det = 2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
  const double n = static_cast<double>(r.size());
  return -0.5 * (y.squaredNorm() + log_det + n * std::log(2.0 * std::numbers::pi));
}

}  // namespace swelldem::infer
