#include "swelldem/ensemble.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "swelldem/error.hpp"
#include "swelldem/random.hpp"

namespace swelldem {
namespace {

bool within_bounds(const Eigen::Vector3d& p) { return p[0] > 0.0 && p[1] > 0.0 && p[1] <= 1.0 && p[2] >= 0.0; }

double quantile(std::vector<double>& v, double q) {
  std::sort(v.begin(), v.end());
  const double h = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(h));
  if (i + 1 >= v.size()) return v.back();
  return v[i] + (h - static_cast<double>(i)) * (v[i + 1] - v[i]);
}

}  // namespace

std::vector<Eigen::Vector3d> sample_parameters(const Eigen::Vector3d& mean, const Eigen::Matrix3d& cov, int n,
                                               std::uint64_t seed) {
  if (n < 1) throw InputError(fmt::format("an ensemble needs at least 1 member, got {}", n));
  if (!within_bounds(mean)) throw InputError("the fitted parameters are outside their bounds; cannot sample around them");
  // Symmetric square root through the eigen-decomposition: works for the
  // semi-definite covariance of a fit with fixed parameters.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (cov + cov.transpose()));
  const Eigen::Vector3d lambda = eig.eigenvalues();
  const double scale = std::max(1e-300, lambda.cwiseAbs().maxCoeff());
  if (lambda.minCoeff() < -1e-10 * scale)
    throw NumericalError(fmt::format("the parameter covariance is not positive semi-definite (eigenvalue {:.3g})",
                                     lambda.minCoeff()));
  const Eigen::Matrix3d root = eig.eigenvectors() * lambda.cwiseMax(0.0).cwiseSqrt().asDiagonal();
  Rng rng(seed);
  std::vector<Eigen::Vector3d> out;
  long rejected = 0;
  while (static_cast<int>(out.size()) < n) {
    const double z0 = rng.normal(), z1 = rng.normal(), z2 = rng.normal();
    const Eigen::Vector3d z(z0, z1, z2);
    Eigen::Vector3d p = mean + root * z;
    if (cov(1, 1) == 0.0) p[1] = mean[1];  // fixed parameters stay exactly fixed
    if (cov(0, 0) == 0.0) p[0] = mean[0];
    if (cov(2, 2) == 0.0) p[2] = mean[2];
    if (within_bounds(p)) {
      out.push_back(p);
    } else if (++rejected > 100L * n + 1000) {
      throw NumericalError(
          "most parameter draws fall outside the bounds (k0 > 0, 0 < beta_k <= 1, gamma_k >= 0): the fit's "
          "uncertainty is too large for a meaningful band; fix a parameter or add data");
    }
  }
  return out;
}

QuantileBand pointwise_band(const std::vector<PredictedCurve>& curves, const std::vector<double>& grid, double q_lo,
                            double q_hi) {
  QuantileBand band;
  if (curves.empty()) return band;
  std::vector<double> values(curves.size());
  for (double x : grid) {
    bool all = true;
    for (std::size_t c = 0; c < curves.size() && all; ++c) {
      const auto v = interpolate(curves[c], x);
      if (!v) all = false;
      else values[c] = *v;
    }
    if (!all) continue;
    band.x.push_back(x);
    band.lo.push_back(quantile(values, q_lo));
    band.hi.push_back(quantile(values, q_hi));
  }
  return band;
}

}  // namespace swelldem
