// workflow/infer.hpp — the inverse calibration: compression tests and measured oedometer curves →
// a posterior of k0, beta_k, gamma_k and tau.
//
// This unit joins the others (fit/ for the tests, compare/ for the measured curves, infer/ for the
// priors, likelihoods, emulator and sampler, the DEM as the model); it writes nothing itself
// (report/infer_report.hpp writes the outputs). Each measured curve comes with its plate force
// and is modelled by the scene at that force: its DEM members (DemForwardModel) share m packings,
// prepared once from seeds scene.seed + j and loaded again at each member's k0 and force, swelled
// by the quasi-static driver at qs_tolerance = 1e-2 with 25 curve points (as calibrate) unless the
// scene overrides say otherwise. The fit of eq. 2 (β_k fixed or chosen by the data, as calibrate
// does) gives the values of the parameters not inferred and the range of k0's prior; the tests
// themselves enter as their likelihood over all three parameters. Priors (documented in
// docs/inference.md): k0 log-uniform on [k0_fit / 10, 10 k0_fit]; beta_k log-uniform on [1e-3, 1];
// gamma_k uniform on [0, 60]; tau log-uniform on [t_end / 50, 2 t_end], t_end the last measured time.
// Members run in parallel on the threads of this process, the same bits for any count (results are
// keyed by their index). Under mpirun every rank prepares the packings and the other ranks then
// serve every round's DEM members (distribute::serve_calls): each call of curves() sends its runs
// as bytes, so the ranks need none of rank 0's rounds, and the results are those of one process.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "swelldem/compare/compare.hpp"
#include "swelldem/dem/preparation.hpp"
#include "swelldem/dem/scene.hpp"
#include "swelldem/distribute/distribute.hpp"
#include "swelldem/fit/compression.hpp"
#include "swelldem/fit/stiffness_fit.hpp"
#include "swelldem/infer/forward_model.hpp"
#include "swelldem/infer/inference.hpp"
#include "swelldem/workflow/calibrate.hpp"

namespace swelldem {

struct InferOptions {
  std::string compression;                 // compression-test CSV or manifest
  fit::CompressionOptions compression_options;
  fit::FitOptions fit;
  std::vector<std::string> measured;       // one file per curve
  std::vector<double> forces;              // N, one per curve, in the same order
  io::ReadOptions measured_input;
  LoggerOptions measured_logger;           // a logger file's swelling start t0 and h0
  std::string scene;                       // scene TOML
  std::vector<std::string> overrides;      // key=value
  std::string params = "k0,beta_k,gamma_k,tau";
  std::optional<double> tau;               // s: fixes tau
  double noise_sd = 0.0;                   // σ of a measured point, Δh/h0
  int budget = 256;                        // DEM member runs over all curves
  int members = 4;                         // packings per design point
  double box_widen = 0.25;                 // the design box past the tests' range, per side (InferenceOptions)
  int threads = 1;
  std::uint64_t seed = 2024;               // of the sampler
  int samples = 10000;                     // kept per chain (4 chains, 5000 burn-in steps each)
  distribute::Done progress;               // after each DEM run of a batch (done of total)
  dem::Progress run_progress;              // inside each DEM run (packings, members): a caller stops by throwing
  std::function<void(const std::string&)> stage;  // each stage of the algorithm
  std::string out = "inference";
};

// The shipped compression tests and scene, and no measured curve.
InferOptions default_infer_options(const std::string& data_dir);

// The DEM as the inference's model: member j of a run is packing j, loaded at the run's k0 and the
// scene's force, swelled with the run's (beta_k, gamma_k); its curve sampled on the scene's grid
// x_end · k / curve_points, k = 0 … curve_points.
class DemForwardModel final : public infer::ForwardModel {
 public:
  // `packings`: prepared ones shared by every model of a run (not owned, at least m of them);
  // `curve`: this model's place among the measured curves; `run_progress`: inside each run.
  DemForwardModel(dem::Scene scene, const std::vector<dem::Packing>* packings, int threads, distribute::Done progress,
                  std::size_t curve = 0, dem::Progress run_progress = {});
  const std::vector<double>& grid() const override { return grid_; }
  // One distributed call (distribute::run_members with inputs) for the runs.
  std::vector<std::optional<Eigen::VectorXd>> curves(const std::vector<infer::ForwardRun>& runs) override;
  // The scene of one run: the run's softening law and, when inferred, its particle friction mu.
  dem::Scene scene_of(const infer::ForwardRun& run) const;
  // The task of a call of curves() made from its inputs, the same on every rank: run i's curve on
  // grid() as bytes (null for a run stopped by a guard). curve_of: the model the inputs are for.
  distribute::Task members(const std::string& inputs) const;
  static std::size_t curve_of(const std::string& inputs);

 private:
  dem::Scene scene_;
  const std::vector<dem::Packing>* packings_;
  int threads_;
  distribute::Done progress_;
  std::size_t curve_ = 0;
  dem::Progress run_progress_;
  std::vector<double> grid_;
};

struct InferResult {
  std::string date;
  double wall_s = 0;
  int ranks = 1;  // MPI ranks that ran the DEM members
  int threads = 1;
  InputFile compression, scene_file;
  std::vector<InputFile> measured;
  std::vector<double> forces;
  std::vector<MeasuredCurve> curves;
  std::vector<std::string> overrides;
  dem::Scene scene;                 // as run (the force of the first curve)
  fit::FitResult fit;
  double noise_sd = 0;
  int budget = 0;
  std::uint64_t seed = 0;
  std::vector<std::string> notes;   // decisions taken from the inputs (tau dropped for an x axis, ...)
  infer::InferenceResult inference;
};

// Refuses bad options before any DEM run (InputError naming the option): --measured and --force
// not in pairs, an unknown parameter name, a budget below the design's need, a time axis without
// tau inferred or fixed.
InferResult infer_posterior(const InferOptions& options);

}  // namespace swelldem
