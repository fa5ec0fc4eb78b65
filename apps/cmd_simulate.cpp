// swelldem simulate — one DEM oedometer run: curve.csv, summary.json, curve.png, VTK snapshots.
#include <cstdio>
#include <memory>

#include <fmt/format.h>

#include "commands.hpp"
#include "swelldem/dem/packing_file.hpp"
#include "swelldem/dem/scene.hpp"
#include "swelldem/dem/simulation.hpp"
#include "swelldem/error.hpp"
#include "swelldem/io/output.hpp"
#include "swelldem/report/run_report.hpp"
#include "options.hpp"

namespace swelldem::cli {

void add_simulate(CLI::App& root) {
  struct Options {
    std::string config = std::string(SWELLDEM_SOURCE_DIR) + "/data/scenes/oedometer.toml";
    std::string packing;
    double force = 0.0;
    std::vector<std::string> sets;
    std::string out = "simulate_out";
    int vtk_every = 0;
    int threads = 0;
    bool json = false, quiet = false, no_plot = false;
  };
  auto o = std::make_shared<Options>();
  auto* c = root.add_subcommand(
      "simulate",
      "DEM oedometer: spheres swelling (eq. 1) and softening (eq. 2) under a constant top force, x driven by eq. 3. "
      "Writes curve.csv, summary.json, curve.png (and VTK snapshots) into --out. A run stopped by a stability guard "
      "exits with status 3 and keeps curve.csv up to the stop, marking the folder with INCOMPLETE and summary.json "
      "\"complete\": false, unless --out holds an earlier complete run: that is kept untouched and the incomplete "
      "curve is not written.\n" + registry_help());
  auto* config = c->add_option("--config", o->config, "scene file (TOML, every key with its unit)")
                     ->capture_default_str()
                     ->check(input_file());
  c->add_option("--packing", o->packing,
                "a prepared packing (swelldem prepare): the run swells it instead of preparing one. The scene is the "
                "packing's own unless --config is given; deposition keys that differ from the packing's are refused, "
                "loading keys that differ (k0, force, friction, ...) are applied by loading the packing again")
      ->check(input_file());
  auto* force = c->add_option("--force", o->force,
                               "N, constant downward force on the top plate (> 0) [default: the scene's force]");
  c->add_option("--set", o->sets, "override a scene key: --set key=value (repeatable), e.g. --set n_particles=100");
  c->add_option("--out", o->out, "results folder")->capture_default_str();
  c->add_option("--vtk-every", o->vtk_every, "swelling steps between VTK snapshots in OUT/vtk (0 = none)")
      ->capture_default_str()
      ->check(non_negative());
  c->add_option("--threads", o->threads,
                fmt::format("threads of the DEM engine in the swelling phase; the curve is the same bits for any "
                            "count [default: 0 = automatic, all cores from {} particles on, one below]",
                            dem::kAutoThreadsMinParticles))
      ->check(thread_count(0));
  c->add_flag("--json", o->json, "print one JSON summary object on stdout");
  c->add_flag("--quiet", o->quiet, "no progress bar");
  c->add_flag("--no-plot", o->no_plot, "do not draw curve.png (no gnuplot needed)");
  c->callback([o, config, force] {
    std::optional<dem::Packing> packing;
    if (!o->packing.empty()) packing = dem::read_packing(o->packing);
    dem::SceneSources sources;  // file:line of each key, for validate's refusals
    dem::Scene scene;
    if (packing && config->count() == 0) {
      scene = packing->scene;
      for (const auto& kv : o->sets) {
        dem::set_override(scene, kv);
        std::string key = kv.substr(0, kv.find('='));
        key.erase(0, key.find_first_not_of(" \t"));
        key.erase(key.find_last_not_of(" \t") + 1);
        sources[key] = Location{"--set " + kv, 0, 0, ""};  // a refusal names the --set
      }
    } else {
      scene = dem::load_scene(o->config, o->sets, &sources);
    }
    if (force->count() > 0) {
      scene.force = o->force;
      sources["force"] = Location{"--force", 0, 0, ""};
    }
    dem::validate(scene, sources);  // explains a refused force (why F must be > 0)
    io::OutputDir out(o->out, {o->config, o->packing});
    report::Progress bar("simulate", o->quiet || o->json);
    dem::RunOptions run;
    run.progress = report::run_progress(bar);
    run.snapshot_every = o->vtk_every;
    run.threads = o->threads;
    if (o->vtk_every > 0) {
      std::filesystem::create_directories(out.path("vtk"));
      run.snapshot = [&out](const dem::Engine& e, long step, double x) {
        out.write(fmt::format("vtk/particles_{:09d}.vtk", step),
                  report::particles_vtk(e, fmt::format("swelldem x={:.6g} step={} plate_y={:.9g}", x, step, e.plate().y)));
      };
    }
    const dem::RunResult r = packing ? dem::swell(*packing, scene, run) : dem::run_oedometer(scene, run);
    bar.finish();
    const auto summary = report::summary_json(scene, r);
    out.write("curve.csv", report::curve_csv(r));
    out.write("summary.json", summary.dump(2) + "\n");
    out.write("scene.toml", dem::to_toml(scene));
    if (!r.complete) out.write(io::kIncompleteName, r.stop_message + "\n");
    if (!o->no_plot) report::plot_curve(out.path("curve.png"), r);
    if (!r.complete && out.target_holds_complete_run())
      throw NumericalError(fmt::format("the run stopped early: {}; {} holds an earlier complete run, which is kept "
                                       "untouched (an incomplete run never replaces a complete one; give another "
                                       "--out to keep the incomplete curve)",
                                       r.stop_message, o->out));
    out.commit();
    if (o->json) std::printf("%s\n", summary.dump().c_str());
    if (!r.complete)
      throw NumericalError(fmt::format("the run stopped early; {} keeps curve.csv up to the stop (marked by the file "
                                       "INCOMPLETE and \"complete\": false in summary.json): {}",
                                       o->out, r.stop_message));
    if (!o->json && !o->quiet)
      std::fprintf(stderr, "h0 = %.6g m, peak dh/h0 = %.5g at x = %.4g, final dh/h0 = %.5g; %ld steps in %.1f s\n", r.h0,
                   r.peak_dh_h0, r.peak_x, r.final_dh_h0, r.steps, r.wall_s);
  });
}

}  // namespace swelldem::cli
