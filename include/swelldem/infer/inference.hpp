// infer/inference.hpp — the algorithm: few model runs, an emulator, MCMC on the posterior.
//
// 1. The compression-only posterior (priors × compression_likelihood.hpp) is sampled by tempered
//    SMC from the prior (tempered_smc.hpp): it costs no model run and says where the tests allow
//    (k0, beta_k, gamma_k) to be — a long, curved ridge, which chains from one start do not cover.
// 2. The design box: per stiffness parameter, the 0.5–99.5 % range of that posterior widened by
//    a share of it on each side (box_widen, 25 %), within the prior (the full prior range without
//    compression tests).
// 3. Round 1: a Halton design (design.hpp) of D1 points in the box, each run with the same m
//    packings (common packings: the design means differ by the parameters, not by which packings
//    were drawn), per measured curve (each curve has its own load, hence its own model).
// 4. The packing scatter Σ (packing_scatter.hpp) pooled over the design points; the emulator
//    (emulator.hpp) of the mean curve; the joint posterior sampled with the emulator's prediction:
//    mean μ(θ), covariance Σ + Σ/m + V(θ) — Σ/m because the mean of m fixed packings is not the
//    mean over all packings, V the emulator's own uncertainty.
// 5. Round 2 (refinement): D2 points taken evenly from the joint posterior's samples, predicted
//    by the round-1 emulator before they run (the held-out error), run, and everything of step 4
//    made again on all points. The final posterior is sampled from that.
// The joint posterior is restricted to the design box in the stiffness parameters: outside it
// the compression tests leave no posterior mass (by the box's construction) and the emulator
// would extrapolate. A budget of B runs gives B / (m · curves) points per curve, 60 % in round 1;
// round 1 needs at least 5 points per free stiffness parameter, or the budget is refused.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "swelldem/infer/emulator.hpp"
#include "swelldem/infer/forward_model.hpp"
#include "swelldem/infer/packing_scatter.hpp"
#include "swelldem/infer/posterior.hpp"
#include "swelldem/infer/sampler.hpp"
#include "swelldem/infer/tempered_smc.hpp"

namespace swelldem::infer {

struct CurveInput {
  MeasuredCurve measured;
  ForwardModel* model = nullptr;   // not owned
  double x_max = 0.5;
  std::string label;               // e.g. "F = 5 N", for messages and the report
};

struct InferenceOptions {
  int budget = 256;                // model runs allowed over all curves
  int members = 4;                 // packings per design point
  double first_round = 0.6;        // share of the points in round 1
  double box_widen = 0.25;         // the design box beyond the tests' 0.5–99.5 % range, per side, as a share of it
  double noise_sd = 0.0;           // σ of every measured curve, Δh/h0
  SamplerOptions sampler;          // the joint posterior's chains; its seed seeds the SMC too
  SmcOptions smc;                  // the compression-only posterior
  std::string budget_option = "--budget";  // named in a refusal
  std::function<void(const std::string&)> stage;  // told of each stage (none: silent)
};

struct RoundReport {
  int points = 0, runs = 0, stopped = 0;
  double held_out_rms = std::numeric_limits<double>::quiet_NaN();  // round-1 emulator at these points
};

struct CurveReport {
  std::string label;
  std::vector<RoundReport> rounds;
  Eigen::MatrixXd design;          // all design points (z of the stiffness parameters), rows
  Eigen::MatrixXd design_means;    // their mean curves
  PackingScatter scatter;
  double loo_rms = 0;              // leave-one-out error of the final emulator over the design means
  double scatter_rms = 0;          // sqrt(mean diag Σ): one packing's typical distance from the mean
  int components = 0;
  std::shared_ptr<const CurveEmulator> emulator;
  std::vector<double> grid;
};

struct InferenceResult {
  ParameterSet parameters;
  std::vector<int> stiffness_index;    // positions in parameters.free of the stiffness parameters
  Eigen::VectorXd box_lo, box_hi;      // design box (stiffness coordinates)
  std::optional<PosteriorSamples> compression_only;
  PosteriorSamples joint;
  std::vector<CurveReport> curves;
  int model_runs = 0;
  int members = 0;
  double box_widen = 0;                // as run (InferenceOptions::box_widen)
  // The predicted mean curve and covariance of one sample (Σ + Σ/m + V) for curve c at full values v.
  CurvePrediction predict(std::size_t c, const ParameterValues& v) const;
};

// The minimum budget for `stiffness_free` free stiffness parameters and `curves` curves.
int minimum_budget(int stiffness_free, int curves, const InferenceOptions& options);
// Refuses (InputError naming options.budget_option) a budget below minimum_budget().
void check_budget(int stiffness_free, int curves, const InferenceOptions& options);

InferenceResult run_inference(const ParameterSet& parameters, const std::optional<CompressionLikelihood>& compression,
                              const std::vector<CurveInput>& curves, const InferenceOptions& options);

}  // namespace swelldem::infer
