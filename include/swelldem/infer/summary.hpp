// infer/summary.hpp — what a posterior says: each parameter's mean, sd and 95 % interval, the
// correlations, whether the data moved it off its prior, and the posterior predictive band.
//
// Summaries are of the parameter's value v (k0 in N/m², tau in s), from the equally weighted
// samples: mean, sd, and the equal-tailed 95 % interval (2.5 and 97.5 % quantiles). Correlations
// are those of the sampled coordinates z (ln v or v), where the posterior is nearest a Gaussian.
// "Informed" compares the posterior's sd in z with the prior's, (z_hi − z_lo)/√12: a ratio above
// 0.8 means the data left the parameter at (or near) its prior. The predictive band of a curve
// is that of one more lab sample: over posterior draws θ_s, the predicted mean μ_s(x) and the
// sample covariance C_s (packing scatter, the emulator's own uncertainty), plus σ²: mean
// E_s[μ_s], variance Var_s[μ_s] + E_s[diag C_s] + σ², band ± 1.96 sd (normal approximation).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "swelldem/infer/inference.hpp"

namespace swelldem::infer {

struct ParameterSummary {
  std::string name;
  double mean = 0, sd = 0, lo = 0, hi = 0;  // of v
  double sd_ratio = 0;                      // posterior sd / prior sd, in z
  bool informed() const { return sd_ratio < 0.8; }
};

// The q-quantile of samples, linear between order statistics.
double sample_quantile(std::vector<double> v, double q);

std::vector<ParameterSummary> summarise(const PosteriorSamples& s, const ParameterSet& p);
Eigen::MatrixXd correlations(const PosteriorSamples& s);

struct PredictiveBand {
  std::vector<double> x, mean, lo, hi, sd;
};

// Over `draws` samples taken evenly from the joint posterior.
PredictiveBand predictive_band(const InferenceResult& r, std::size_t curve, double noise_sd, int draws = 200);

// The posterior median of tau (s), or the fixed value.
double tau_median(const InferenceResult& r);

}  // namespace swelldem::infer
