// calibrate.hpp — the main job: compression tests → fit of eq. 2 → DEM
// prediction → comparison with a measured oedometer curve → report.
//
// This unit only joins the others (fit/, dem/, compare, ensemble); it holds no
// physics of its own. Every output goes into one io::OutputDir, committed at
// the very end, so a failure anywhere (bad file, fit not identifiable, a DEM
// guard stop) leaves no half-written folder. The plate force comes from the
// scene, from --force (N), or from a stress: the 2D layer is one mean particle
// diameter thick, so F = p · W · d̄ (W the box width); the report states it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "swelldem/compare.hpp"
#include "swelldem/dem/scene.hpp"
#include "swelldem/fit/compression.hpp"
#include "swelldem/fit/stiffness_fit.hpp"

namespace swelldem {

struct CalibrateOptions {
  std::string compression;              // compression-test CSV
  std::string measured;                 // measured oedometer CSV
  std::string scene;                    // scene TOML
  std::vector<std::string> overrides;   // key=value, applied after the file
  std::optional<double> force;          // N
  std::optional<double> stress_kpa;     // kPa, converted with F = p W d̄
  fit::CompressionOptions compression_options;
  fit::FitOptions fit;
  std::optional<double> tau;            // s, for a measured time axis (fitted when unset)
  int ensemble = 0;                     // DEM runs sampled from the fit covariance (0 = no band)
  std::uint64_t ensemble_seed = 2024;
  int threads = 1;
  bool quiet = true;
  bool plots = true;
  std::string out = "calibration";
};

// The shipped inputs (absolute paths in the source tree): data/compression,
// data/oedometer and data/scenes.
CalibrateOptions default_calibrate_options();

// F = p W d̄ for a stress p (Pa) on the 2D layer of the scene.
double force_from_stress(const dem::Scene& scene, double stress_pa);

// Runs the pipeline and writes every file into options.out. Returns the
// summary that is also written as calibrate.json.
nlohmann::json calibrate(const CalibrateOptions& options);

}  // namespace swelldem
