// infer/posterior.hpp — the log-posterior of an inverse calibration: priors, compression tests, curves.
//
// ln p(z | data) = ln prior(z) + ln L_compression(k0, beta_k, gamma_k) + Σ_c ln L_c(θ, τ) + const,
// in the sampled coordinates z of the free parameters (prior.hpp: the prior is flat in z inside its
// box). Each measured curve c has its own predictor of the model at θ — the exact model, or an
// emulator of the DEM's ensemble mean with its uncertainty — and its likelihood (curve_likelihood.hpp);
// one τ is shared by all curves (one material, one humidity protocol). Without compression tests or
// curves, the respective terms are left out (the compression-only posterior has no curve).
#pragma once

#include <functional>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "swelldem/infer/compression_likelihood.hpp"
#include "swelldem/infer/curve_likelihood.hpp"
#include "swelldem/infer/prior.hpp"

namespace swelldem::infer {

// The model's side at the full values (k0, beta_k, gamma_k, tau, mu); tau is not used.
using CurvePredictor = std::function<CurvePrediction(const ParameterValues& v)>;

struct CurveTerm {
  CurveLikelihood likelihood;
  CurvePredictor predict;
};

struct Posterior {
  ParameterSet parameters;
  std::optional<CompressionLikelihood> compression;
  std::vector<CurveTerm> curves;

  // -inf outside the prior's box.
  double log_density(const Eigen::VectorXd& z) const;
};

// The stiffness law of the full parameter vector (k0, beta_k, gamma_k, tau, mu).
SofteningLaw law_of(const ParameterValues& values);

}  // namespace swelldem::infer
