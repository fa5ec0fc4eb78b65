// swelldem prepare — loaded packings, one file per seed, for simulate --packing and calibrate --packings.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "commands.hpp"
#include "swelldem/dem/scene.hpp"
#include "swelldem/distribute/distribute.hpp"
#include "swelldem/error.hpp"
#include "swelldem/io/output.hpp"
#include "swelldem/distribute/parallel.hpp"  // default_threads
#include "swelldem/report/prepare_report.hpp"
#include "swelldem/report/progress.hpp"
#include "swelldem/workflow/prepare.hpp"
#include "option_groups.hpp"
#include "options.hpp"
#include "shipped_data.hpp"

namespace swelldem::cli {

namespace {

struct PrepareArgs {
  SceneArgs scene{shipped_data("scenes/oedometer.toml"), {}};
  int count = 1;
  int threads = default_threads();
  OutputArgs output;
};

// One line per stopped packing on stderr; returns how many stopped and the first one's message.
std::pair<std::size_t, std::string> report_stops(const std::vector<PreparedPacking>& packings) {
  std::size_t failed = 0;
  std::string first;
  for (std::size_t i = 0; i < packings.size(); ++i) {
    if (packings[i].complete()) continue;
    std::fprintf(stderr, "packing %zu (seed %llu) stopped: %s\n", i, static_cast<unsigned long long>(packings[i].seed),
                 packings[i].stop_message.c_str());
    if (failed++ == 0) first = packings[i].stop_message;
  }
  return {failed, first};
}

void run_prepare_command(const PrepareArgs& o) {
  dem::SceneSources sources;  // file:line of each key, for validate's refusals
  const dem::Scene scene = dem::load_scene(o.scene.config, o.scene.sets, &sources);
  dem::validate(scene, sources);
  dem::check_seed_span(scene, static_cast<std::uint64_t>(o.count), "--count");
  // Claimed before the preparation (a second run into it is refused now) by rank 0, which writes the outputs.
  std::optional<io::OutputDir> out;
  if (distribute::is_root()) out.emplace(o.output.out, std::vector<std::filesystem::path>{o.scene.config});
  const auto n = static_cast<std::size_t>(o.count);
  report::Progress bar(fmt::format("prepare ({} packings)", n), o.output.quiet || o.output.json);
  const std::vector<PreparedPacking> packings = prepare_packings(scene, n, o.threads, bar.counter());
  bar.finish();
  const auto [failed, first_stop] = report_stops(packings);
  const nlohmann::json summary = report::prepare_json(scene, packings, distribute::ranks(), o.threads);
  report::write_prepared(*out, packings, summary);
  out->commit();
  if (o.output.json) std::printf("%s\n", summary.dump(2).c_str());
  else if (!o.output.quiet)
    std::fprintf(stderr, "wrote %zu packings to %s/ (ranks: %d, threads: %d)\n", n - failed, o.output.out.c_str(),
                 distribute::ranks(), o.threads);
  if (failed > 0)
    throw NumericalError(fmt::format("{} of {} packings stopped on a stability guard and were not written (see "
                                     "prepare.json); first: {}",
                                     failed, n, first_stop));
}

}  // namespace

void add_prepare(CLI::App& root) {
  auto o = std::make_shared<PrepareArgs>();
  auto* c = root.add_subcommand(
      "prepare",
      "Prepare loaded packings (cloud, deposition, plate loaded with F, equilibrium) for the scene's seed and the "
      "next --count - 1 seeds, one file per seed, OUT/packing_<seed>.json, plus OUT/prepare.json. `simulate "
      "--packing FILE` and `calibrate --packings OUT` swell them without preparing again; a scene that differs "
      "from a packing only in k0, k_wall, force, friction, plate mass or the load ramp loads the stored deposit "
      "again at the cost of the loading alone (the same bits as a fresh preparation deposited at the stored "
      "packing's stiffness).");
  add_scene_options(*c, o->scene, "scene file (TOML)", "override a scene key, key=value (repeatable), e.g. --set seed=11");
  c->add_option("--count", o->count, "packings: seeds seed, seed + 1, ..., seed + count - 1")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  add_threads_option(*c, o->threads,
                     "packings prepared in parallel, per MPI rank under mpirun [default: the cores this process may use]");
  add_output_options(*c, o->output, {"output folder", "print the summary (prepare.json) on stdout", "no progress line", ""})
      ->required();
  c->callback([o] { run_prepare_command(*o); });
}

}  // namespace swelldem::cli
