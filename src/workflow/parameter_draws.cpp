#include "swelldem/workflow/parameter_draws.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "swelldem/error.hpp"
#include "swelldem/random.hpp"

namespace swelldem {
namespace {

bool within_bounds(const Eigen::Vector3d& p) { return p[0] > 0.0 && p[1] > 0.0 && p[1] <= 1.0 && p[2] >= 0.0; }

}  // namespace

Eigen::Vector3d as_vector(const SofteningLaw& law) { return {law.k0, law.beta_k, law.gamma_k}; }

std::vector<SofteningLaw> sample_parameters(const SofteningLaw& fitted, const Eigen::Matrix3d& cov, int n,
                                           std::uint64_t seed) {
  const Eigen::Vector3d mean = as_vector(fitted);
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
  std::vector<SofteningLaw> out;
  long rejected = 0;
  while (static_cast<int>(out.size()) < n) {
    const double z0 = rng.normal(), z1 = rng.normal(), z2 = rng.normal();
    const Eigen::Vector3d z(z0, z1, z2);
    Eigen::Vector3d p = mean + root * z;
    for (int i = 0; i < 3; ++i)
      if (cov(i, i) == 0.0) p[i] = mean[i];  // fixed parameters stay exactly fixed
    if (within_bounds(p)) {
      out.emplace_back(p[0], p[1], p[2]);
    } else if (++rejected > 100L * n + 1000) {
      throw NumericalError(
          "most parameter draws fall outside the bounds (k0 > 0, 0 < beta_k <= 1, gamma_k >= 0): the fit's "
          "uncertainty is too large for a meaningful band; fix a parameter or add data");
    }
  }
  return out;
}

}  // namespace swelldem
