// workflow/parameter_draws.hpp — draws of the stiffness law's parameters from a fit's covariance.
//
// An ensemble member's parameters are one draw of (k0, beta_k, gamma_k) ~ N(fitted, covariance):
// the fit's uncertainty carried into the prediction. A draw is a SofteningLaw (eq. 2), the one type
// the parameters have from the fit to the scene; the covariance is the fit's 3x3 matrix in the
// order k0, beta_k, gamma_k, the only place where the parameters are positions in a vector.
// Fixed parameters (zero variance) stay exactly fixed; draws outside the physical bounds are
// redrawn; the normal deviates come from swelldem::Rng, so a seeded ensemble is the same on every
// machine.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "swelldem/material.hpp"

namespace swelldem {

// (k0, beta_k, gamma_k) in the covariance's order.
Eigen::Vector3d as_vector(const SofteningLaw& law);

// n draws ~ N(fitted, cov) within bounds (k0 > 0, 0 < beta_k <= 1, gamma_k >= 0).
// Throws NumericalError if the covariance is not positive semi-definite or if
// draws keep falling outside the bounds (the interval is then meaningless).
std::vector<SofteningLaw> sample_parameters(const SofteningLaw& fitted, const Eigen::Matrix3d& cov, int n,
                                            std::uint64_t seed);

}  // namespace swelldem
