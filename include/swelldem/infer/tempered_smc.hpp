// infer/tempered_smc.hpp — sequential Monte Carlo from the prior to the posterior, by tempering.
//
// The compression tests alone constrain a long, curved ridge in (k0, beta_k, gamma_k): for a
// beta_k near 1 the softening hardly shows at the tested water contents, so gamma_k spreads over
// most of its prior while k0 and beta_k bend with it, and the ridge may carry separate modes.
// Random-walk chains started at one point explore such a target badly (they stay on one part of
// the ridge, split R̂ far above 1), and everything built on their quantiles — the design box above
// all — inherits the miss. A population that starts from the prior itself cannot miss a part of
// the ridge the prior covers: N particles drawn uniformly from the prior's box (the prior is flat
// in the sampled coordinates z, prior.hpp) are moved through the tempered targets
//   π_φ(z) ∝ prior(z) · L(z)^φ,  0 = φ_0 < φ_1 < … < φ_T = 1,
// each step choosing φ_{t+1} so that the effective sample size of the incremental weights
// L^(φ_{t+1} − φ_t) is half the particles (Jasra, Stephens, Doucet and Tsagaris 2011), then
// resampling them systematically to equal weights and moving each by random-walk Metropolis
// steps that leave π_φ invariant (proposal (2.38²/d) times the particles' covariance, Del Moral,
// Doucet and Jasra 2006), as many steps as make nine in ten particles move at least once
// (at most max_moves). The result is N equally weighted draws of the posterior; the same seed gives
// the same draws on every machine. The cost, a few hundred thousand density evaluations, suits a
// cheap density (the compression tests' likelihood), not one that runs a model.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "swelldem/infer/sampler.hpp"

namespace swelldem::infer {

struct SmcOptions {
  int particles = 4000;
  double ess_fraction = 0.5;  // effective sample size kept at each tempering step
  int max_moves = 40;         // Metropolis steps per particle and tempering step, at most
  std::uint64_t seed = 2024;
};

// Posterior draws of prior(z) · exp(log_likelihood(z)), the prior uniform on the box [lo, hi] in z.
// `log_likelihood` may return -inf (no support). In the result, chains = 1, log_density holds
// log_likelihood at each draw, acceptance that of the last step's moves, rhat and ess are empty
// (the draws are not a chain). Throws NumericalError when no particle of the prior has support.
PosteriorSamples tempered_smc(const LogDensity& log_likelihood, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                              const SmcOptions& options);

// Systematic resampling: for normalised weights w, N indices in increasing order, index i
// repeated about N w_i times, from one uniform u in [0, 1).
std::vector<int> systematic_resample(const Eigen::VectorXd& w, double u);

}  // namespace swelldem::infer
