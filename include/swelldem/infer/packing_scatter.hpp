// infer/packing_scatter.hpp — the covariance over x of how far one packing's curve lies from the mean.
//
// One lab sample is one packing: its curve differs from the ensemble mean at the same parameters
// by a smooth, strongly correlated deviation (rearrangements shift the whole curve after them).
// The covariance of that deviation over the x grid is estimated from member curves grouped by
// parameter point: each member's residual from its own group's mean, pooled over the groups (the
// scatter taken as the same at every point of the design — what it ignores: a scatter that grows
// or shrinks with the parameters). With a few dozen residuals on a grid of 25 points the sample
// covariance is noisy and may be singular, so it is shrunk towards its diagonal with the
// Schäfer–Strimmer (2005) estimate of the intensity,
//   λ* = Σ_{i≠j} Var̂(s_ij) / Σ_{i≠j} s_ij²,  Σ = λ* diag(S) + (1 − λ*) S,
// which keeps every variance and damps the correlations that the data do not support.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace swelldem::infer {

struct PackingScatter {
  Eigen::MatrixXd covariance;  // G × G, shrunk
  double shrinkage = 0.0;      // λ* in [0, 1]
  int residuals = 0;           // member curves that entered
  int dof = 0;                 // residuals − groups
};

// `curves` holds one member curve per row (on the common grid); `group` the parameter point of each
// row. Groups with one member add nothing. Throws NumericalError when no group has two members.
PackingScatter packing_scatter(const Eigen::MatrixXd& curves, const std::vector<int>& group);

}  // namespace swelldem::infer
