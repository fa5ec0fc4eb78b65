// fit/covariance.hpp — is the fitted eq. 2 determined, and how well.
//
// After the solve: an estimate on its bound, a rank-deficient covariance or an
// interval of β_k or γ_k leaving its admissible range means the data do not
// determine the parameters, and the fit is refused with the parameters
// involved and what to fix (a Refusal, so the choice of β_k can quote it).
// Otherwise the covariance of (k0, β_k, γ_k) from ceres::Covariance, scaled by
// the reduced χ² the weights call for (see FitResult::covariance_scaled), and
// the 95 % intervals and correlations from it.
#pragma once

#include <Eigen/Core>

#include "swelldem/fit/fit_state.hpp"

namespace swelldem::fit::detail {

// Refusal when a free estimate ended on its bound.
void check_bounds(const FitState& f);
// Sets residual counts, χ², degrees of freedom and the covariance scale of res.
void covariance_scale(const FitState& f, FitResult& res);
// The covariance in SI, scaled when res says so; zero for fixed parameters. Refusal when rank deficient.
Eigen::Matrix3d compute_covariance(FitState& f, const FitResult& res);
// Values, standard errors, 95 % intervals and correlations into res.
void fill_estimates(const FitState& f, FitResult& res, const Eigen::Matrix3d& cov);
// Refusal when the intervals show the parameters cannot be separated; a warning when only k0's reaches 0.
void check_identifiability(const FitState& f, FitResult& res);

}  // namespace swelldem::fit::detail
