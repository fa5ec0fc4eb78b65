#include "swelldem/workflow/calibrate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>

#include <fmt/format.h>

#include "swelldem/dem/packing_file.hpp"
#include "swelldem/distribute/distribute.hpp"
#include "swelldem/error.hpp"
#include "swelldem/io/clock.hpp"
#include "swelldem/io/output.hpp"
#include "swelldem/fit/lack_of_fit.hpp"

namespace fs = std::filesystem;

namespace swelldem {
namespace {

// The scene file and the user's overrides (each key's place kept for validate's refusals), the
// prediction's driver settings where no --set gave the key, then the force.
dem::Scene prediction_scene(const CalibrateOptions& o, CalibrationResult& r) {
  dem::SceneSources sources;
  dem::Scene scene = dem::load_scene(o.scene, o.overrides, &sources);
  auto set_by_user = [&sources](const std::string& key) {
    const auto it = sources.find(key);
    return it != sources.end() && it->second.origin == dem::KeyOrigin::set_option;
  };
  auto driver_sets = [&](const std::string& key, auto& field, auto value) {
    if (set_by_user(key)) return;
    field = value;
    sources[key] = dem::option_source("--driver " + std::string(dem::to_string(o.driver)));
  };
  driver_sets("driver", scene.driver, o.driver);
  if (o.driver == dem::Driver::quasi_static) {
    driver_sets("qs_tolerance", scene.qs_tolerance, 1e-2);
    driver_sets("curve_points", scene.curve_points, 25);
  }
  if (o.force && o.stress_kpa) throw InputError("give either --force or --stress-kpa, not both");
  r.force_how = "from the scene file";
  if (o.force) {
    scene.force = *o.force;
    sources["force"] = dem::option_source("--force");
    r.force_how = "given with --force";
  } else if (o.stress_kpa) {
    scene.force = force_from_stress(scene, *o.stress_kpa * 1e3);
    sources["force"] = dem::option_source("--stress-kpa");
    if (scene.dimension == 3)
      r.force_how = fmt::format("from the stress p = {:.6g} kPa as F = p · π D²/4 with D = {:.6g} mm (the cylinder)",
                                *o.stress_kpa, scene.width * 1e3);
    else
      r.force_how = fmt::format(
          "from the stress p = {:.6g} kPa as F = p · W · d̄ with W = {:.6g} mm and d̄ = {:.6g} µm (the 2D layer is one "
          "mean diameter thick)",
          *o.stress_kpa, scene.width * 1e3, 0.5 * (scene.d_min + scene.d_max) * 1e6);
  }
  dem::validate(scene, sources);
  return scene;
}

// The stored packings of a folder (swelldem prepare), sorted by seed.
std::vector<dem::Packing> read_packings(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(Location{dir, 0, 0, ""}, "not a folder of packings (swelldem prepare --out)");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && name.rfind("packing_", 0) == 0 && e.path().extension() == ".json") files.push_back(e.path());
  }
  if (files.empty()) throw InputError(Location{dir, 0, 0, ""}, "holds no packing_<seed>.json files (swelldem prepare --out)");
  std::vector<dem::Packing> packings;
  for (const auto& f : files) packings.push_back(dem::read_packing(f));
  std::sort(packings.begin(), packings.end(), [](const auto& a, const auto& b) { return a.scene.seed < b.scene.seed; });
  return packings;
}

}  // namespace

CalibrateOptions default_calibrate_options(const std::string& data_dir) {
  CalibrateOptions o;
  o.compression = data_dir + "/compression/synthetic_couscous.csv";
  o.measured = data_dir + "/oedometer/measured_F0.5N.csv";
  o.scene = data_dir + "/scenes/oedometer.toml";
  return o;
}

double force_from_stress(const dem::Scene& scene, double stress_pa) {
  if (scene.dimension == 3) return stress_pa * dem::plate_area(scene);  // the cylinder's cross-section
  return stress_pa * scene.width * 0.5 * (scene.d_min + scene.d_max);
}

CalibrationResult calibrate(const CalibrateOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  CalibrationResult r;
  r.date = io::utc_now();
  r.threads = o.threads;
  r.ranks = distribute::ranks();
  // Inputs first: every refusal happens before any long computation.
  const dem::Scene scene = prediction_scene(o, r);
  r.stress_kpa = o.stress_kpa;
  r.overrides = o.overrides;
  r.data = fit::read_compression_csv(o.compression, o.compression_options);
  // A manifest's test files are inputs too: --out must not hold one. Rank 0 writes the outputs, so
  // it alone claims the folder (the other ranks learn of a refusal from it).
  std::optional<io::OutputClaim> claim;
  if (!o.out.empty() && distribute::is_root()) {
    const auto files = fit::input_files(r.data);
    claim.emplace(o.out, io::TargetKind::folder, std::vector<fs::path>(files.begin(), files.end()));
  }
  const MeasuredCurve measured = read_measured_curve(o.measured, o.measured_input, o.measured_logger);
  r.compression = {o.compression, r.data.sha256};
  r.measured = {o.measured, io::sha256_file(o.measured)};
  r.scene_file = {o.scene, io::sha256_file(o.scene)};
  std::vector<dem::Packing> stored;
  if (!o.packings.empty()) {
    stored = read_packings(o.packings);
    r.packings = o.packings;
  }

  // 1. Fit eq. 2.
  r.fit = fit::fit_stiffness(r.data, o.fit);
  fit::refuse_lack_of_fit(r.data, r.fit);  // before the DEM, unless --accept-lack-of-fit
  const SofteningLaw fitted = r.fit.law();

  // 2. The ensemble prediction.
  EnsembleOptions eo;
  eo.members = o.members;
  eo.draw_seed = o.draw_seed;
  eo.threads = o.threads;
  eo.packings = stored.empty() ? nullptr : &stored;
  eo.progress = o.progress;
  eo.run_progress = o.run_progress;
  r.prediction = predict_ensemble(scene, fitted, r.fit.covariance, eo);
  r.prediction.band = with_measurement_noise(r.prediction.band, o.noise_sd);
  r.draw_seed = o.draw_seed;
  r.scene = dem::with_softening(scene, fitted);

  // 3. Compare with the measurement.
  CompareOptions co;
  co.x_max = scene.x_max;
  co.tau = o.tau;
  r.comparison = compare_with_band(measured, r.prediction.band, co);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace swelldem
