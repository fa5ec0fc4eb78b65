// infer/sampler.hpp — adaptive Metropolis on a log-density in the prior's coordinates.
//
// The posterior of a handful of parameters (k0, beta_k, gamma_k, tau in z = ln v or v, prior.hpp)
// is sampled by random-walk Metropolis with a Gaussian proposal whose covariance is learned during
// the burn-in (Haario, Saksman and Tamminen 2001: (2.38² / d) times the chain's covariance so far,
// plus a small ridge), then frozen, so the kept samples come from a plain Metropolis chain with a
// fixed proposal and target the posterior exactly. Several chains start spread around a given
// point; their agreement is checked with the split R̂ (Gelman et al., BDA3 §11.4) and the
// effective sample size from the chains' autocorrelation (Geyer's initial positive sequence). The
// random numbers come from swelldem::Rng, seeded, so a run is the same on every machine.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

namespace swelldem::infer {

using LogDensity = std::function<double(const Eigen::VectorXd& z)>;  // -inf: outside the support

struct SamplerOptions {
  int chains = 4;
  int burn_in = 3000;        // per chain: adaptation, then discarded
  int samples = 5000;        // per chain, kept
  std::uint64_t seed = 2024;
};

struct PosteriorSamples {
  Eigen::MatrixXd z;                 // (chains · samples) × d, chain after chain
  std::vector<double> log_density;   // at each row
  int chains = 0;
  std::vector<double> rhat, ess;     // per parameter
  double acceptance = 0.0;           // of the kept steps
};

// `start`: a point of finite density; `spread`: per-coordinate sd for the chains' starting points
// and the first proposal. Throws NumericalError when the density is not finite at `start`.
PosteriorSamples sample_posterior(const LogDensity& log_density, const Eigen::VectorXd& start,
                                  const Eigen::VectorXd& spread, const SamplerOptions& options);

// Split R̂ of one parameter over equal-length chains (columns of `draws`, one per chain).
double split_rhat(const Eigen::MatrixXd& draws);
// Effective sample size of one parameter over chains (columns), Geyer's initial positive sequence.
double effective_sample_size(const Eigen::MatrixXd& draws);

}  // namespace swelldem::infer
