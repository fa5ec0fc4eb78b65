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
//
// How much data the estimate rests on is not the count of residuals. The design points are run
// on the same m packings, and a packing's deviation from the mean is largely the same at every
// point (its rearrangements are those of its geometry): residuals of one packing at different
// points are then one sample, not many. The residuals are split by a two-way least-squares fit
// (group means, then packing effects) into the sum of squares the packings share across groups,
// SS_p with ν_p = rank(groups, packings) − groups degrees of freedom (m − 1 when every group
// holds the same m packings), and the rest, SS_r with ν_r = residuals − rank (the packing ×
// parameter interaction). The pooled estimate is their sum over ν_p + ν_r; its effective degrees
// of freedom are Satterthwaite's,
//   ν = (SS_p + SS_r)² / (SS_p² / ν_p + SS_r² / ν_r),
// between ν_p (a deviation wholly shared: m − 1) and ν_p + ν_r (residuals − groups: packings
// independent between the points). Sums of squares are over the whole grid.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace swelldem::infer {

struct PackingScatter {
  Eigen::MatrixXd covariance;  // G × G, shrunk
  double shrinkage = 0.0;      // λ* in [0, 1]
  int residuals = 0;           // member curves that entered
  int residual_dof = 0;        // residuals − groups: the divisor of the covariance (ν_p + ν_r)
  int packings = 0;            // distinct packings among them
  int shared_dof = 0;          // ν_p: of the packings' effect shared across groups
  double shared_fraction = 0;  // SS_p / (SS_p + SS_r)
  double dof = 0;              // ν: the effective degrees of freedom of the covariance
};

// `curves` holds one member curve per row (on the common grid); `group` the parameter point of each
// row, `packing` its packing. Groups with one member add nothing. Throws NumericalError when no
// group has two members.
PackingScatter packing_scatter(const Eigen::MatrixXd& curves, const std::vector<int>& group,
                               const std::vector<int>& packing);

}  // namespace swelldem::infer
