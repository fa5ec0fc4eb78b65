// ensemble.hpp — propagating the fit's uncertainty into a prediction band.
//
// The fitted (k0, β_k, γ_k) come with a covariance. sample_parameters draws
// parameter sets from the normal distribution it defines (fixed parameters
// have zero variance and stay fixed), redrawing any set outside the physical
// bounds (k0 > 0, 0 < β_k ≤ 1, γ_k ≥ 0), so every DEM run is valid. Normal
// deviates come from swelldem::Rng (random.hpp), so a seeded ensemble is the
// same on every machine. pointwise_band turns the N predicted
// curves into quantiles of Δh/h0 at each x of a common grid.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "swelldem/compare.hpp"

namespace swelldem {

// n parameter vectors (k0, beta_k, gamma_k) ~ N(mean, cov), within bounds.
// Throws NumericalError if the covariance is not positive semi-definite or if
// draws keep falling outside the bounds (the interval is then meaningless).
std::vector<Eigen::Vector3d> sample_parameters(const Eigen::Vector3d& mean, const Eigen::Matrix3d& cov, int n,
                                               std::uint64_t seed);

struct QuantileBand {
  std::vector<double> x, lo, hi;  // lo/hi: quantiles q_lo and q_hi at each x
};

// Quantiles (linear between order statistics, "type 7") of the curves at each
// x of `grid` where every curve is defined (grid points outside any curve's
// range are dropped: no extrapolation).
QuantileBand pointwise_band(const std::vector<PredictedCurve>& curves, const std::vector<double>& grid,
                            double q_lo = 0.025, double q_hi = 0.975);

}  // namespace swelldem
