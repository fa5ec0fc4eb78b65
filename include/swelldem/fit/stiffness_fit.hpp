// fit/stiffness_fit.hpp — fit of eq. 2, k(x) = k0 [β_k + (1 − β_k) e^(−γ_k x)], with Ceres.
//
// Second stage of the stiffness fitter (docs/fit.md has the statistics). Two modes:
//  * two-stage (the paper's): eq. 2 against the group means of the per-test
//    stiffness k_i, weighted by 1/SE² of each mean (or uniformly). With a
//    robust loss the residuals are the single tests, (k_i − k(x_g)) / s_g with
//    s_g the group's robust (MAD) scatter, so the loss can down-weight one test;
//    without a loss this is the same fit as on the means (the sum of squares
//    splits into a within-group constant plus the weighted means' term).
//  * global: all raw points inside the window at once, F_ij = K_i·2r_i·δ_ij
//    with K_i = k(x_g) + τ_g z_i: each test's deviation from the curve is a
//    random effect z_i ~ N(0, 1) (a residual of its own), τ_g the group's
//    scatter net of measurement noise, and the point residuals are scaled by
//    the measurement noise σ. So every point counts, the group scatter is
//    modelled, and the covariance of (k0, β_k, γ_k) accounts for both noise
//    sources. A robust loss acts on both kinds of residual (post-break points
//    of a brittle test; outlying tests); without one, the points of a test
//    share one residual block (the same sum of squares, fewer blocks).
// Bounds k0 > 0, 0 < β_k ≤ 1, γ_k ≥ 0; any parameter can be fixed. Initial
// values: a log-linear fit and a profile scan over γ_k (eq. 2 is linear in
// k0·β_k and k0·(1 − β_k) for fixed γ_k); the best converged start wins.
// Uncertainty from ceres::Covariance, scaled by a reduced χ²: with weights
// 1/SE² (or τ_g and σ) by the group-level q = Σ_g (mean_g − k(x_g))² /
// var(mean_g) / (G − p), intervals from Student t with G − p degrees of
// freedom (Knapp–Hartung; weights estimated from ~10 tests per group alone
// give intervals too short); with uniform weights by the fit's own reduced χ²
// on residuals − p degrees of freedom; with G = p unscaled, normal intervals
// (FitResult::covariance_scaled says which). A fit that does not
// converge, ends on a bound, or whose parameters cannot all be identified is a
// NumericalError that says which parameters and what to do; too few water
// contents for the free parameters is an InputError pointing at the column.
//
// Three decisions are made from the data and reported with their reason:
//  * the model: by default (choose_beta) β_k is fitted when the data identify
//    it and need it — the fit with β_k free passes every check above, leaves a
//    degree of freedom, and an extra-sum-of-squares F test of the group means
//    rejects β_k = 0.01 at beta_level (0.01) — and otherwise fixed at 0.01
//    (Table 1).
//  * lack of fit: each group mean against the curve, t_g = (mean_g − k(x_g)) /
//    SE_g with n_g − 1 degrees of freedom, mapped to a normal score u_g, and
//    Σ u_g² against χ² with (groups − free parameters) degrees of freedom.
//    With uniform weights (one variance for all tests) it is the classical
//    F test of lack of fit against pure error instead.
//    Rejected below lack_of_fit_level (0.01). The fit is still returned;
//    fit::lack_of_fit_refused() (fit/lack_of_fit.hpp) says whether a caller
//    stops, fit::refuse_lack_of_fit() (fit/lack_of_fit.hpp) stops with the message.
//  * flags: a test is an outlier against the other tests of its group (robust
//    z from the group's median and Qn scatter), not against the curve; a test
//    whose window R² is below min_r2 is flagged brittle, and with
//    Brittle::exclude it is left out of the group means and the fit.
//
// The stages, one unit each, in the order fit_stiffness runs them: the data
// the fit uses and its scales (fit/fit_state.hpp), starting points
// (fit/starts.hpp), the Ceres solves (fit/residuals.hpp, fit/solve.hpp),
// bounds, covariance and identifiability (fit/covariance.hpp), group results
// and lack of fit (fit/lack_of_fit.hpp), per-test results and flags
// (fit/test_flags.hpp), the choice of β_k (fit/beta_choice.hpp); the options
// in fit/fit_options.hpp. Ceres stays inside the .cpp files of src/fit/.
//
// Usage:
//   auto data = swelldem::fit::read_compression_csv(path, {});
//   swelldem::fit::FitOptions opt;                  // two-stage, beta_k chosen by the data
//   swelldem::fit::FitResult fit = swelldem::fit::fit_stiffness(data, opt);
//   fit.k0(), fit.parameters.k0.se, fit.parameters[Parameter::beta_k].fixed
//   fit.covariance (3×3 of k0, beta_k, gamma_k, zeros for fixed; index(Parameter) gives a row)
//   fit.beta_choice.reason, fit.lack_of_fit.p_value, fit.lack_of_fit.rejected
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "swelldem/fit/compression.hpp"
#include "swelldem/fit/fit_options.hpp"
#include "swelldem/fit/parameter.hpp"
#include "swelldem/material.hpp"

namespace swelldem::fit {

struct ParameterEstimate {
  double value = 0.0;
  double se = 0.0;          // 0 for a fixed parameter
  double ci_low = 0.0, ci_high = 0.0;  // 95 % interval (value, value for fixed)
  double dof = 0.0;         // degrees of freedom of the interval's Student t (inf: normal)
  double critical = 0.0;    // ci = value ± critical · se
  bool fixed = false;
};

struct TestFit {
  double fitted = 0.0;      // k(x_g) from eq. 2 (N/m²)
  double residual = 0.0;    // k_i − fitted (N/m²)
  double z = 0.0;           // (k_i − group median) / flag_scale of its group: against the other tests, not the curve
  double weight = 1.0;      // robust weight the loss gave (1 without a loss)
  double effect = 0.0;      // global mode: fitted K_i/(2r) − k(x_g), the test's random effect (N/m²)
  double point_weight = 1.0;  // global mode: mean robust weight of the test's window points (a break lowers it)
  bool flagged = false;
  bool excluded = false;    // left out of the fit (a brittle test with Brittle::exclude)
  std::string reason;       // why it is flagged ("" if not)
};

struct GroupFit {
  double x = 0.0;           // water content (fraction)
  std::size_t count = 0;    // tests the fit used (all, or without the brittle ones)
  double mean = 0.0, sd = 0.0, se = 0.0;  // of those tests (N/m²)
  double fitted = 0.0;      // k(x_g) (N/m²)
  double residual = 0.0;    // mean − fitted
  double z = 0.0;           // residual / SE of the mean
  double band_se = 0.0;     // standard error of the fitted curve at x_g (delta method)
  double tau = 0.0;         // global mode: random-effect scatter τ_g used (N/m²)
  double flag_scale = 0.0;  // robust (Qn) scatter of all the group's tests, the scale of the tests' z (N/m²)
};

struct SolverReport {
  bool converged = false;
  int iterations = 0;       // of the start that was kept (+ the global stage)
  int starts_tried = 0;
  int starts_converged = 0;
  double initial_cost = 0.0, final_cost = 0.0;
  std::string termination;  // Ceres termination type
  std::string message;      // Ceres message
  std::string linear_solver;
  double seconds = 0.0;     // wall time of fit_stiffness
};

// How β_k came to be free or fixed.
struct BetaChoice {
  bool by_data = false;     // true: decided by the data (choose_beta); false: as the options say
  bool free = false;
  std::string reason;
  double p_value = std::numeric_limits<double>::quiet_NaN();  // of the F test, when both fits were made
};

// Goodness of fit of eq. 2 against the group means (see the top of this file).
struct LackOfFit {
  bool tested = false;      // false: no degree of freedom left (groups ≤ free parameters)
  double statistic = 0.0;   // Σ u_g² (uniform weights: the F ratio)
  double dof = 0.0;         // groups with ≥ 2 tests − free parameters
  double p_value = 0.0;     // NaN when not tested
  double level = 0.01;
  bool rejected = false;    // p_value < level
  std::vector<std::size_t> worst_groups;  // indices of up to 3 groups, largest |z| first
};

struct FitResult {
  FitOptions options;
  PerParameter<ParameterEstimate> parameters;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();   // of (k0, beta_k, gamma_k), rows index(p); zero for fixed
  Eigen::Matrix3d correlation = Eigen::Matrix3d::Zero();  // identity entries for fixed
  // Intervals: value ± t(dof)·se. The weights (1/SE², or τ_g and σ) are
  // estimated from ~10 tests per group; intervals from them alone are too
  // short (coverage ≈ 89 % on the shipped design). The covariance is therefore
  // scaled by the group-level reduced χ² (q = Σ_g (mean_g − k(x_g))²/var(mean_g)
  // / (G − p)) and intervals use Student t with G − p degrees of freedom
  // (Knapp–Hartung): coverage 92–94 % over 1000 replicates (tests). For
  // two-stage fits q is the fit's own reduced χ².
  // With uniform weights: the fit's reduced χ² and residuals − p degrees of
  // freedom. With G = p nothing can be estimated: unscaled, z intervals.
  bool covariance_scaled = false;  // true: multiplied by reduced_chi2 (see above)
  BetaChoice beta_choice;
  LackOfFit lack_of_fit;
  std::size_t n_tests = 0, n_groups = 0, n_points = 0, n_free = 0;
  std::size_t n_excluded = 0;  // tests left out of the fit (brittle, with Brittle::exclude)
  std::size_t n_brittle = 0;   // tests whose window R² is below min_r2
  std::size_t n_residuals = 0;
  double chi2 = 0.0;        // 2 × final cost of the fit (Σ of squared scaled residuals, robustified)
  double dof = 0.0;         // degrees of freedom of the covariance scale: G − p (or residuals − p, uniform)
  double reduced_chi2 = 0.0;  // the covariance scale q (NaN when dof < 1)
  double rmse = 0.0;        // RMS of group mean − k(x_g) (N/m²)
  double r2 = 0.0;          // 1 − Σ (mean − fit)² / Σ (mean − mean of means)² over groups
  double rmse_points = 0.0; // global mode: RMS of F − K_i 2r δ over window points (N)
  double sigma_noise = 0.0; // global mode: measurement noise σ used (N)
  std::vector<GroupFit> groups;
  std::vector<TestFit> tests;
  std::vector<std::string> flagged_tests;
  std::vector<std::string> warnings;  // e.g. a k0 interval reaching 0
  SolverReport solver;

  double k0() const { return parameters.k0.value; }
  double beta_k() const { return parameters.beta_k.value; }
  double gamma_k() const { return parameters.gamma_k.value; }
  SofteningLaw law() const { return SofteningLaw(k0(), beta_k(), gamma_k()); }
  // eq. 2 at x, and its standard error from the covariance (delta method).
  double stiffness(double x) const;
  double stiffness_se(double x) const;
};

// Fits eq. 2. Throws InputError for options or data that cannot define the
// problem, NumericalError when the problem cannot be solved or identified.
FitResult fit_stiffness(const CompressionData& data, const FitOptions& options);

// Two-sided 95 % quantile of Student's t with `dof` degrees of freedom (dof ≥ 1).
double student_t95(double dof);

}  // namespace swelldem::fit
