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
#include "swelldem/distribute/distribute.hpp"
#include "swelldem/error.hpp"
#include "swelldem/io/output.hpp"
#include "swelldem/report/progress.hpp"
#include "swelldem/distribute/parallel.hpp"
#include "swelldem/report/run_report.hpp"
#include "swelldem/report/sweep_report.hpp"
#include "swelldem/workflow/sweep.hpp"
#include "option_groups.hpp"
#include "options.hpp"
#include "shipped_data.hpp"

namespace swelldem::cli {

namespace {

struct SweepArgs {
  SceneArgs scene{shipped_data("scenes/oedometer.toml"), {}};
  std::vector<double> forces;
  double f_min = 0.01, f_max = 5.0;
  int n = 10;
  int threads = default_threads();
  OutputArgs output{"sweep_out"};
};

void print_sweep_table(const std::vector<SweepRun>& runs, const std::string& out, int threads) {
  std::printf("%10s %12s %8s %12s  %-20s %-20s\n", "force_N", "peak_dh_h0", "peak_x", "final_dh_h0", "DEM regime",
              "1D model regime");
  for (const auto& r : runs)
    std::printf("%10.4g %12.5f %8.4f %12.5f  %-20s %-20s%s\n", r.force, r.result.peak_dh_h0, r.result.peak_x,
                r.result.final_dh_h0, report::dem_regime_name(r).c_str(), to_string(r.model1d_regime).c_str(),
                r.result.complete ? "" : "  (stopped early)");
  std::printf("written to %s/ (ranks: %d, threads: %d)\n", out.c_str(), distribute::ranks(), threads);
}

void run_sweep_command(const SweepArgs& o) {
  dem::SceneSources sources;  // file:line of each key, for validate's refusals
  const dem::Scene scene = dem::load_scene(o.scene.config, o.scene.sets, &sources);
  if (o.forces.empty() && o.f_min > o.f_max)
    refuse_option("--f-min", fmt::format("{} N is above --f-max {} N", o.f_min, o.f_max));
  SweepOptions so;
  so.forces = o.forces.empty() ? log_spaced_forces(o.f_min, o.f_max, o.n) : o.forces;
  check_sweep_forces(so.forces);
  dem::Scene first = scene;
  first.force = so.forces.front();
  dem::validate(first, sources);  // the scene's refusals before any run starts
  // Claimed before the runs (a second run into it is refused now) by rank 0, which writes the outputs.
  std::optional<io::OutputDir> out;
  if (distribute::is_root()) out.emplace(o.output.out, std::vector<std::filesystem::path>{o.scene.config});
  so.threads = o.threads;
  report::Progress bar(fmt::format("sweep ({} forces)", so.forces.size()), o.output.quiet || o.output.json);
  so.progress = bar.counter("forces");
  const auto runs = run_sweep(scene, so);
  bar.finish();
  const nlohmann::json j = report::write_sweep(*out, scene, runs, distribute::ranks(), o.threads, !o.output.no_plot);
  const std::string stopped = report::stopped_runs(runs);
  if (!stopped.empty() && out->target_holds_complete_run())
    throw NumericalError(fmt::format("{}{} holds an earlier complete sweep, which is kept untouched (an incomplete "
                                     "run never replaces a complete one; give another --out to keep this one)",
                                     stopped, o.output.out));
  out->commit();
  if (o.output.json) std::printf("%s\n", j.dump(2).c_str());
  else print_sweep_table(runs, o.output.out, o.threads);
  if (!stopped.empty())
    throw NumericalError(fmt::format("{}a stability guard stopped {} of the sweep; the other forces' results are kept "
                                     "in {} (marked by INCOMPLETE)",
                                     stopped, std::count(stopped.begin(), stopped.end(), '\n') == 1 ? "one run" : "runs",
                                     o.output.out));
}

}  // namespace

void add_sweep(CLI::App& root) {
  auto o = std::make_shared<SweepArgs>();
  auto* c = root.add_subcommand(
      "sweep",
      "Force sensitivity study (paper Fig. 2): one DEM run per plate force on the same packing (deposited once, "
      "loaded under each force), in parallel "
      "(identical results for any thread count). Writes curve_F<force>N.csv per force, sweep.csv and sweep.png, and "
      "prints the DEM regime beside the 1D model's regime at the equivalent load (the overlap of a contact carrying "
      "the plate's stress on one column of a mean diameter square: F/(width d) in the 2D layer, F/(pi width^2/4) in "
      "the 3D cylinder; docs/model.md). A force stopped by a stability guard "
      "is reported (exit 3) and the other forces' results are kept, the folder marked with INCOMPLETE, unless --out "
      "holds an earlier complete run: that is kept untouched. Each force is given once.");
  add_scene_options(*c, o->scene, "scene file (TOML)", "override a scene key, key=value (repeatable)");
  c->add_option("--forces", o->forces, "explicit list of forces in N (overrides --f-min/--f-max/--n)")
      ->check(positive());
  c->add_option("--f-min", o->f_min, "smallest force, N")->capture_default_str()->check(positive());
  c->add_option("--f-max", o->f_max, "largest force, N")->capture_default_str()->check(positive());
  c->add_option("--n", o->n, "number of log-spaced forces")->capture_default_str()->check(CLI::Range(1, 1000));
  add_threads_option(*c, o->threads, "runs in parallel, per MPI rank under mpirun [default: the cores this process may use]");
  add_output_options(*c, o->output,
                     {"output folder", "print one JSON object on stdout instead of a table", "no progress line",
                      "do not draw sweep.png"})
      ->capture_default_str();
  c->callback([o] { run_sweep_command(*o); });
}

}  // namespace swelldem::cli
