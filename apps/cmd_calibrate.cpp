// swelldem calibrate — the main job: fit eq. 2, predict with a DEM ensemble, compare, report.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include <fmt/format.h>

#include "commands.hpp"
#include "fit_cli.hpp"
#include "input_cli.hpp"
#include "swelldem/workflow/calibrate.hpp"
#include "swelldem/distribute/distribute.hpp"
#include "swelldem/error.hpp"
#include "swelldem/io/output.hpp"
#include "swelldem/distribute/parallel.hpp"
#include "swelldem/report/calibrate_report.hpp"
#include "swelldem/report/progress.hpp"
#include "option_groups.hpp"
#include "options.hpp"
#include "shipped_data.hpp"

namespace swelldem::cli {

namespace {

struct CalibrateArgs {
  CalibrateOptions c = default_calibrate_options(shipped_data(""));
  SceneArgs scene{c.scene, {}};
  CompressionArgs compression = compression_args(c);
  double force = -1.0, stress_kpa = -1.0, tau_h = -1.0;
  std::string driver = "quasi_static";
  RecordCli record;
  OutputArgs output{c.out};
  MeasuredArgs measured;
};

// The library's options from the command line's.
CalibrateOptions calibrate_options(const CalibrateArgs& o) {
  CalibrateOptions opt = o.c;
  opt.scene = o.scene.config;
  opt.overrides = o.scene.sets;
  opt.out = o.output.out;
  if (o.force != -1.0) opt.force = o.force;
  if (o.stress_kpa != -1.0) opt.stress_kpa = o.stress_kpa;
  if (o.tau_h != -1.0) opt.tau = o.tau_h * 3600.0;
  apply_compression_options(o.compression, opt);
  apply_record_options(o.record, opt.compression_options);
  apply_measured_options(o.measured, opt);
  opt.driver = dem::driver_from_name(o.driver);
  opt.plots = !o.output.no_plot;
  return opt;
}

void run_calibrate_command(const CalibrateArgs& o) {
  CalibrateOptions opt = calibrate_options(o);
  // The folder is claimed before the long computation (a second run into it is refused now, not at
  // the end) by rank 0, which writes the outputs.
  std::optional<io::OutputClaim> claim;
  if (distribute::is_root())
    claim.emplace(opt.out, io::TargetKind::folder,
                  std::vector<std::filesystem::path>{opt.compression, opt.measured, opt.scene, opt.packings});
  report::Progress bar(fmt::format("ensemble ({} members)", opt.members), o.output.quiet || o.output.json);
  opt.progress = bar.counter();
  CalibrationResult r;
  const auto files = report::calibrate_and_write(opt, r);
  bar.finish();
  for (int i : r.prediction.stopped)
    std::fprintf(stderr, "member %d stopped by a stability guard and left out of the band: %s\n", i,
                 r.prediction.members[static_cast<std::size_t>(i)].stop_message().c_str());
  if (o.output.json) {
    auto j = report::calibration_json(r);
    j["out"] = opt.out;
    j["files"] = files;
    std::printf("%s\n", j.dump(2).c_str());
    return;
  }
  std::printf("%s", report::calibration_text(r, opt.out).c_str());
}

// The inputs: compression tests, measured curve, scene, and how to read them.
void add_calibrate_inputs(CLI::App& c, CalibrateArgs& o) {
  add_record_options(c, o.record);  // first, so that --help lists its group before the fit's, as `fit --help` does
  add_compression_options(
      c, o.compression,
      {"compression-test CSV or manifest",
       "standard deviation of the measurement's own noise, in dh/h0: the band becomes the interval for one "
       "measured point, t sqrt(sd^2 (1 + 1/N) + noise^2), below 1 [default: 0, the DEM's band alone]",
       fraction()});
  c.add_option("--measured", o.c.measured, "measured oedometer CSV (x or time_s/time_min/time_h; dh_h0 or dh_h0_percent)")
      ->capture_default_str()
      ->check(input_file());
  add_measured_options(c, o.measured, "measured curve");
  add_scene_options(c, o.scene, "scene file (TOML)", "override a scene key, key=value (repeatable; after the driver settings)");
  c.add_option("--force", o.force, "plate force F in N [default: the scene's]")->check(positive());
  c.add_option("--stress-kpa", o.stress_kpa, "vertical stress in kPa, applied as F = p * W * d_mean (dimension = 3: F = p * pi W^2/4, W the cylinder diameter)")
      ->check(positive());
  c.add_option("--tau-h", o.tau_h, "tau of eq. 3 in hours for a measured time axis [default: fitted]")
      ->check(positive());
}

// The ensemble: members, driver, stored packings, draws.
void add_calibrate_ensemble(CLI::App& c, CalibrateArgs& o) {
  c.add_option("--members", o.c.members,
               "ensemble members, each a new packing and a parameter draw (1: one run with the fitted parameters, "
               "no band)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  c.add_option("--driver", o.driver,
               "swelling driver: quasi_static (qs_tolerance 1e-2, 25 curve points unless --set) or rate (the "
               "scene's steps)")
      ->capture_default_str()
      ->check(CLI::IsMember(dem::driver_names()));
  c.add_option("--packings", o.c.packings,
               "folder of stored packings (swelldem prepare --out), one per member, used instead of preparing them")
      ->check(CLI::ExistingDirectory);
  c.add_option("--seed", o.c.draw_seed, "seed of the parameter draws")->capture_default_str();
}

}  // namespace

void add_calibrate(CLI::App& root) {
  auto o = std::make_shared<CalibrateArgs>();
  o->c.threads = default_threads();
  auto* c = root.add_subcommand(
      "calibrate",
      "The main job. Fits eq. 2 to single-particle compression tests, predicts the oedometer curve with an ensemble "
      "of DEM runs (each member a new packing and a draw of k0, beta_k, gamma_k from the fit's covariance), "
      "compares the measured dh/h0 curve with the ensemble mean and its 95 % predictive band, and writes fit.json, "
      "fit.png, curves_w<w>.png (every compression test's record per water content, with its contact and window), "
      "cycles.png (with cyclic tests), band.csv, members.csv, residuals.csv, compare.png, calibrate.json and report.md into --out. With no "
      "arguments it runs on the shipped data (data/compression, data/oedometer, data/scenes).");
  add_calibrate_inputs(*c, *o);
  add_calibrate_ensemble(*c, *o);
  add_threads_option(*c, o->c.threads,
                     "members run in parallel, per MPI rank under mpirun [default: the cores this process may use]");
  add_output_options(*c, o->output,
                     {"output folder", "print the summary (calibrate.json) as one JSON object on stdout",
                      "no progress line", "no PNG figures"})
      ->capture_default_str();
  c->callback([o] { run_calibrate_command(*o); });
}

}  // namespace swelldem::cli
