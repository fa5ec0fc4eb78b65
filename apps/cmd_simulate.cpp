// swelldem simulate — one DEM oedometer run: curve.csv, summary.json, curve.png, a VTK time series.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "commands.hpp"
#include "swelldem/dem/packing_file.hpp"
#include "swelldem/dem/scene.hpp"
#include "swelldem/dem/simulation.hpp"
#include "swelldem/error.hpp"
#include "swelldem/io/output.hpp"
#include "swelldem/report/run_report.hpp"
#include "swelldem/report/vtk_series.hpp"
#include "swelldem/workflow/simulation_scene.hpp"
#include "option_groups.hpp"
#include "options.hpp"
#include "shipped_data.hpp"

namespace swelldem::cli {

namespace {

struct SimulateArgs {
  SceneArgs scene{shipped_data("scenes/oedometer.toml"), {}};
  std::string packing;
  double force = 0.0;
  int vtk_every = 0;
  int threads = 0;
  OutputArgs output{"simulate_out"};
  const CLI::Option* config = nullptr;  // given or not
  const CLI::Option* force_option = nullptr;
};

// The scene of the run: a stored packing's own (with --set) unless --config is given, else the
// file's with --set; then --force.
dem::Scene simulation_scene(const SimulateArgs& o, const std::optional<dem::Packing>& packing) {
  SimulationSceneRequest request{o.scene.config, o.config->count() > 0, o.scene.sets, std::nullopt, "--force"};
  if (o.force_option->count() > 0) request.force = o.force;
  return swelldem::simulation_scene(request, packing);
}

// The run's VTK time series (report/vtk_series.hpp): a frame every `every` swelling steps. The side
// walls are drawn 1.5 times the first frame's plate height high (higher if the plate rises above),
// so that the cell keeps its size over the series.
void add_snapshots(dem::RunOptions& run, report::VtkSeries& series, int every) {
  run.snapshot_every = every;
  run.snapshot = [&series, walls = 0.0](const dem::Engine& e, long step, double x) mutable {
    if (walls == 0.0) walls = 1.5 * e.plate().y;
    const report::VtkFrame f = report::vtk_frame(e, step, x, std::max(walls, e.plate().y));
    series.add_frame(step, f.particles, f.cell);
  };
}

void run_simulate_command(const SimulateArgs& o) {
  std::optional<dem::Packing> packing;
  if (!o.packing.empty()) packing = dem::read_packing(o.packing);
  const dem::Scene scene = simulation_scene(o, packing);
  io::OutputDir out(o.output.out, {o.scene.config, o.packing});
  report::Progress bar("simulate", o.output.quiet || o.output.json);
  dem::RunOptions run;
  run.progress = report::run_progress(bar);
  run.threads = o.threads;
  std::optional<report::VtkSeries> series;
  if (o.vtk_every > 0) add_snapshots(run, series.emplace(out), o.vtk_every);
  const dem::RunResult r = packing ? dem::swell(*packing, scene, run) : dem::run_oedometer(scene, run);
  bar.finish();
  const auto summary = report::summary_json(scene, r);
  out.write("curve.csv", report::curve_csv(r));
  out.write("summary.json", summary.dump(2) + "\n");
  out.write("scene.toml", dem::to_toml(scene));
  if (!r.complete) out.write(io::kIncompleteName, r.stop_message + "\n");
  if (series) series->write_collection();
  if (!o.output.no_plot) report::plot_curve(out.path("curve.png"), r);
  if (!r.complete && out.target_holds_complete_run())
    throw NumericalError(fmt::format("the run stopped early: {}; {} holds an earlier complete run, which is kept "
                                     "untouched (an incomplete run never replaces a complete one; give another "
                                     "--out to keep the incomplete curve)",
                                     r.stop_message, o.output.out));
  out.commit();
  if (o.output.json) std::printf("%s\n", summary.dump().c_str());
  if (!r.complete)
    throw NumericalError(fmt::format("the run stopped early; {} keeps curve.csv up to the stop (marked by the file "
                                     "INCOMPLETE and \"complete\": false in summary.json): {}",
                                     o.output.out, r.stop_message));
  if (!o.output.json && !o.output.quiet)
    std::fprintf(stderr, "h0 = %.6g m, peak dh/h0 = %.5g at x = %.4g, final dh/h0 = %.5g; %ld steps in %.1f s\n", r.h0,
                 r.peak_dh_h0, r.peak_x, r.final_dh_h0, r.steps, r.wall_s);
}

}  // namespace

void add_simulate(CLI::App& root) {
  auto o = std::make_shared<SimulateArgs>();
  auto* c = root.add_subcommand(
      "simulate",
      "DEM oedometer: spheres swelling (eq. 1) and softening (eq. 2) under a constant top force, x driven by eq. 3. "
      "Writes curve.csv, summary.json, scene.toml, curve.png (and with --vtk-every a VTK time series: run.pvd and "
      "vtk/*.vtp) into --out. A run stopped by a stability guard "
      "exits with status 3 and keeps curve.csv up to the stop, marking the folder with INCOMPLETE and summary.json "
      "\"complete\": false, unless --out holds an earlier complete run: that is kept untouched and the incomplete "
      "curve is not written.\n" + registry_help());
  o->config = add_scene_options(*c, o->scene, "scene file (TOML, every key with its unit)",
                                "override a scene key: --set key=value (repeatable), e.g. --set n_particles=100");
  c->add_option("--packing", o->packing,
                "a prepared packing (swelldem prepare): the run swells it instead of preparing one. The scene is the "
                "packing's own unless --config is given; deposition keys that differ from the packing's are refused, "
                "loading keys that differ (k0, force, friction, ...) are applied by loading the packing again")
      ->check(input_file());
  o->force_option = c->add_option("--force", o->force,
                                  "N, constant downward force on the top plate (> 0) [default: the scene's force]");
  c->add_option("--vtk-every", o->vtk_every,
                "swelling steps (a count) between two VTK frames: OUT/run.pvd, the time series ParaView opens (time = "
                "swelling step), lists OUT/vtk/particles_<step>.vtp (centres; radius, diameter in m, velocity in m/s, "
                "contact force in N (2D: its magnitude; 3D: the vector), x, stiffness, omega in rad/s (2D: about z; "
                "3D: the vector)) and OUT/vtk/cell_<step>.vtp (walls or the cylinder about x = z = width/2, base, "
                "plate in m, y up; cell data body: 0 sides, 1 base, 2 plate); 0 = none")
      ->capture_default_str()
      ->check(non_negative());
  add_threads_option(*c, o->threads,
                     fmt::format("threads of the DEM engine in the swelling phase; the curve is the same bits for any "
                                 "count [default: 0 = automatic, all cores from {} particles on ({} in 3D), one "
                                 "below]",
                                 dem::kAutoThreadsMinParticles, dem::kAutoThreadsMinParticles3),
                     0);
  add_output_options(*c, o->output,
                     {"results folder", "print one JSON summary object on stdout", "no progress bar",
                      "do not draw curve.png (no gnuplot needed)"})
      ->capture_default_str();
  c->callback([o] { run_simulate_command(*o); });
}

}  // namespace swelldem::cli
