// workflow/calibrate.hpp — the main job: compression tests → fit of eq. 2 → ensemble DEM prediction →
// comparison with a measured oedometer curve → report.
//
// This unit only joins the others (fit/, prediction, ensemble, compare); it holds no physics of
// its own and writes nothing itself: calibrate() returns a CalibrationResult and
// report/calibrate_report.hpp writes every file of it into one io::OutputDir, committed at the
// very end, so a failure anywhere (bad file, fit not identifiable, every member stopped) leaves no
// half-written folder. The answer is an ensemble (ensemble_run.hpp): by default 32 members, each a
// new packing and a draw of (k0, beta_k, gamma_k) from the fit's covariance, swelled by the
// quasi-static driver at qs_tolerance = 1e-2 with 25 curve points (the cheapest setting shown
// accurate on seed means; docs/benchmarks.md), unless the scene overrides say otherwise. One
// member is one run with the fitted parameters (no band). The plate force comes from the scene,
// from --force (N), or from a stress: the 2D layer is one mean particle diameter thick, so
// F = p · W · d̄ (W the box width); the report states it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "swelldem/compare/compare.hpp"
#include "swelldem/dem/drivers.hpp"
#include "swelldem/dem/scene.hpp"
#include "swelldem/distribute/distribute.hpp"
#include "swelldem/workflow/predictive_band.hpp"
#include "swelldem/fit/compression.hpp"
#include "swelldem/fit/stiffness_fit.hpp"
#include "swelldem/workflow/ensemble_run.hpp"

namespace swelldem {

struct CalibrateOptions {
  std::string compression;              // compression-test CSV
  std::string measured;                 // measured oedometer CSV
  io::ReadOptions measured_input;       // how to read it (the compression file's: compression_options.input)
  LoggerOptions measured_logger;        // a logger file's swelling start t0 and h0
  std::string scene;                    // scene TOML
  std::vector<std::string> overrides;   // key=value, applied after the file and the prediction's driver settings
  std::optional<double> force;          // N
  std::optional<double> stress_kpa;     // kPa, converted with F = p W d̄
  fit::CompressionOptions compression_options;
  fit::FitOptions fit;
  std::optional<double> tau;            // s, for a measured time axis (fitted when unset)
  int members = 32;                     // ensemble members (1: one run with the fitted parameters)
  dem::Driver driver = dem::Driver::quasi_static;  // quasi_static: qs_tolerance 1e-2 and 25 points unless overridden
  std::uint64_t draw_seed = 2024;       // seed of the parameter draws
  double noise_sd = 0;                  // sd of the measurement's own noise in Δh/h0: the band holds it too (0 = none)
  std::string packings;                 // folder of stored packings (swelldem prepare); "" = prepare them
  int threads = 1;
  distribute::Done progress;            // after each ensemble member (done of total), on rank 0; none: silent
  dem::Progress run_progress;           // inside each member's runs (ensemble_run.hpp): a caller stops by throwing
  bool plots = true;
  std::string out = "calibration";
};

// The shipped inputs in the folder `data_dir` where the program keeps its data (the source tree's
// data/ for a build): compression/synthetic_couscous.csv, oedometer/measured_F0.5N.csv and
// scenes/oedometer.toml.
CalibrateOptions default_calibrate_options(const std::string& data_dir);

// F = p W d̄ for a stress p (Pa) on the 2D layer of the scene; F = p π W²/4 on the 3D cylinder (dem::plate_area).
double force_from_stress(const dem::Scene& scene, double stress_pa);

struct InputFile {
  std::string file, sha256;
};

struct CalibrationResult {
  std::string date;                     // UTC, when the run started
  double wall_s = 0;
  int threads = 1;                      // per rank
  int ranks = 1;                        // MPI ranks the ensemble ran on (1 without MPI)
  InputFile compression, measured, scene_file;
  std::vector<std::string> overrides;
  std::string force_how;                // how F was obtained, in words
  std::optional<double> stress_kpa;
  dem::Scene scene;                     // as run: the fitted parameters, the prediction's driver settings
  fit::CompressionData data;
  fit::FitResult fit;
  EnsemblePrediction prediction;
  std::uint64_t draw_seed = 0;          // of the parameter draws
  BandComparison comparison;            // the measured curve against the band and its mean
  std::string packings;                 // the stored packings used ("" = prepared)
};

// Runs the pipeline; writes nothing (report::calibrate_and_write writes its files).
CalibrationResult calibrate(const CalibrateOptions& options);

}  // namespace swelldem
