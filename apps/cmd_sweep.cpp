// swelldem sweep — the paper's force sensitivity study (Fig. 2), in parallel.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include <fmt/format.h>

#include "commands.hpp"
#include "swelldem/dem/scene.hpp"
#include "swelldem/distribute.hpp"
#include "swelldem/error.hpp"
#include "swelldem/io/output.hpp"
#include "swelldem/parallel.hpp"
#include "swelldem/report/run_report.hpp"
#include "swelldem/report/sweep_report.hpp"
#include "swelldem/sweep.hpp"
#include "options.hpp"

namespace swelldem::cli {

void add_sweep(CLI::App& root) {
  struct Options {
    std::string config = std::string(SWELLDEM_SOURCE_DIR) + "/data/scenes/oedometer.toml";
    std::vector<std::string> sets;
    std::vector<double> forces;
    double f_min = 0.01, f_max = 5.0;
    int n = 10;
    int threads = default_threads();
    std::string out = "sweep_out";
    bool json = false, quiet = false, no_plot = false;
  };
  auto o = std::make_shared<Options>();
  auto* c = root.add_subcommand(
      "sweep",
      "Force sensitivity study (paper Fig. 2): one DEM run per plate force on the same packing (deposited once, "
      "loaded under each force), in parallel "
      "(identical results for any thread count). Writes curve_F<force>N.csv per force, sweep.csv and sweep.png, and "
      "prints the DEM regime beside the 1D model's regime at the equivalent load. A force stopped by a stability guard "
      "is reported (exit 3) and the other forces' results are kept, the folder marked with INCOMPLETE, unless --out "
      "holds an earlier complete run: that is kept untouched. Each force is given once.");
  c->add_option("--config", o->config, "scene file (TOML)")->capture_default_str()->check(input_file());
  c->add_option("--set", o->sets, "override a scene key, key=value (repeatable)");
  c->add_option("--forces", o->forces, "explicit list of forces in N (overrides --f-min/--f-max/--n)")
      ->check(positive());
  c->add_option("--f-min", o->f_min, "smallest force, N")->capture_default_str()->check(positive());
  c->add_option("--f-max", o->f_max, "largest force, N")->capture_default_str()->check(positive());
  c->add_option("--n", o->n, "number of log-spaced forces")->capture_default_str()->check(CLI::Range(1, 1000));
  c->add_option("--threads", o->threads,
                "runs in parallel, per MPI rank under mpirun [default: the cores this process may use]")
      ->check(thread_count(1));
  c->add_option("--out", o->out, "output folder")->capture_default_str();
  c->add_flag("--no-plot", o->no_plot, "do not draw sweep.png");
  c->add_flag("--json", o->json, "print one JSON object on stdout instead of a table");
  c->add_flag("--quiet", o->quiet, "no progress line");
  c->callback([o] {
    dem::SceneSources sources;  // file:line of each key, for validate's refusals
    const dem::Scene scene = dem::load_scene(o->config, o->sets, &sources);
    if (o->forces.empty() && o->f_min > o->f_max)
      refuse_option("--f-min", fmt::format("{} N is above --f-max {} N", o->f_min, o->f_max));
    SweepOptions so;
    so.forces = o->forces.empty() ? log_spaced_forces(o->f_min, o->f_max, o->n) : o->forces;
    check_sweep_forces(so.forces);
    dem::Scene first = scene;
    first.force = so.forces.front();
    dem::validate(first, sources);  // the scene's refusals before any run starts
    // Claimed before the runs (a second run into it is refused now) by rank 0, which writes the outputs.
    std::optional<io::OutputDir> out;
    if (distribute::is_root()) out.emplace(o->out, std::vector<std::filesystem::path>{o->config});
    so.threads = o->threads;
    so.quiet = o->quiet || o->json;
    const auto runs = run_sweep(scene, so);
    const auto curve_names = report::sweep_curve_names(runs);
    for (std::size_t i = 0; i < runs.size(); ++i) out->write(curve_names[i], report::curve_csv(runs[i].result));
    out->write("sweep.csv", report::sweep_csv(runs));
    auto j = report::sweep_json(runs);
    j["ranks"] = distribute::ranks();
    j["threads"] = o->threads;
    auto file = j;
    file["scene"] = dem::to_json(scene);
    out->write("sweep.json", file.dump(2) + "\n");
    std::string stopped;
    for (std::size_t i = 0; i < runs.size(); ++i)
      if (!runs[i].result.complete)
        stopped += fmt::format("run {} (F = {} N) stopped: {}\n", i, runs[i].force, runs[i].result.stop_message);
    const bool all_complete = stopped.empty();
    if (!all_complete) out->write(io::kIncompleteName, stopped);
    if (!o->no_plot) report::plot_sweep(out->path("sweep.png"), runs);
    if (!all_complete && out->target_holds_complete_run())
      throw NumericalError(fmt::format("{}{} holds an earlier complete sweep, which is kept untouched (an incomplete "
                                       "run never replaces a complete one; give another --out to keep this one)",
                                       stopped, o->out));
    out->commit();
    if (o->json) {
      std::printf("%s\n", j.dump(2).c_str());
    } else {
      std::printf("%10s %12s %8s %12s  %-20s %-20s\n", "force_N", "peak_dh_h0", "peak_x", "final_dh_h0", "DEM regime",
                  "1D model regime");
      for (const auto& r : runs)
        std::printf("%10.4g %12.5f %8.4f %12.5f  %-20s %-20s%s\n", r.force, r.result.peak_dh_h0, r.result.peak_x,
                    r.result.final_dh_h0, report::dem_regime_name(r).c_str(), to_string(r.model1d_regime).c_str(),
                    r.result.complete ? "" : "  (stopped early)");
      std::printf("written to %s/ (ranks: %d, threads: %d)\n", o->out.c_str(), distribute::ranks(), o->threads);
    }
    if (!all_complete)
      throw NumericalError(fmt::format("{}a stability guard stopped {} of the sweep; the other forces' results are kept "
                                       "in {} (marked by INCOMPLETE)",
                                       stopped, std::count(stopped.begin(), stopped.end(), '\n') == 1 ? "one run" : "runs",
                                       o->out));
  });
}

}  // namespace swelldem::cli
