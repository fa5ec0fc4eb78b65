// swelldem prepare — loaded packings, one file per seed, for simulate --packing and calibrate --packings.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include <fmt/format.h>

#include "commands.hpp"
#include "swelldem/dem/guards.hpp"
#include "swelldem/dem/packing_file.hpp"
#include "swelldem/dem/preparation.hpp"
#include "swelldem/dem/scene.hpp"
#include "swelldem/distribute.hpp"
#include "swelldem/error.hpp"
#include "swelldem/io/output.hpp"
#include "swelldem/parallel.hpp"  // default_threads
#include "swelldem/report/progress.hpp"
#include "options.hpp"

namespace swelldem::cli {

void add_prepare(CLI::App& root) {
  struct Options {
    std::string config = std::string(SWELLDEM_SOURCE_DIR) + "/data/scenes/oedometer.toml";
    std::vector<std::string> sets;
    std::string out;
    int count = 1;
    int threads = default_threads();
    bool json = false, quiet = false;
  };
  auto o = std::make_shared<Options>();
  auto* c = root.add_subcommand(
      "prepare",
      "Prepare loaded packings (cloud, deposition, plate loaded with F, equilibrium) for the scene's seed and the "
      "next --count - 1 seeds, one file per seed, OUT/packing_<seed>.json, plus OUT/prepare.json. `simulate "
      "--packing FILE` and `calibrate --packings OUT` swell them without preparing again; a scene that differs "
      "from a packing only in k0, k_wall, force, friction, plate mass or the load ramp loads the stored deposit "
      "again at the cost of the loading alone (the same bits as a fresh preparation deposited at the stored "
      "packing's stiffness).");
  c->add_option("--config", o->config, "scene file (TOML)")->capture_default_str()->check(input_file());
  c->add_option("--set", o->sets, "override a scene key, key=value (repeatable), e.g. --set seed=11");
  c->add_option("--count", o->count, "packings: seeds seed, seed + 1, ..., seed + count - 1")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  c->add_option("--threads", o->threads,
                "packings prepared in parallel, per MPI rank under mpirun [default: the cores this process may use]")
      ->check(thread_count(1));
  c->add_option("--out", o->out, "output folder")->required();
  c->add_flag("--json", o->json, "print the summary (prepare.json) on stdout");
  c->add_flag("--quiet", o->quiet, "no progress line");
  c->callback([o] {
    dem::SceneSources sources;  // file:line of each key, for validate's refusals
    const dem::Scene scene = dem::load_scene(o->config, o->sets, &sources);
    dem::validate(scene, sources);
    // Claimed before the preparation (a second run into it is refused now) by rank 0, which writes the outputs.
    std::optional<io::OutputDir> out;
    if (distribute::is_root()) out.emplace(o->out, std::vector<std::filesystem::path>{o->config});
    const auto n = static_cast<std::size_t>(o->count);
    report::Progress bar(fmt::format("prepare ({} packings)", n), o->quiet || o->json);
    // One packing per seed over the ranks and threads: its file's text, or the guard stop's message.
    const auto bytes = distribute::run_members(
        n, o->threads,
        [&](std::size_t i) {
          dem::Scene s = scene;
          s.seed = scene.seed + i;
          try {
            const dem::Packing p = dem::prepare(s);
            return distribute::to_bytes({{"text", dem::packing_json(p)},
                                         {"row",
                                          {{"seed", s.seed},
                                           {"file", dem::packing_file_name(s.seed)},
                                           {"h0", p.h0},
                                           {"deposition_steps", p.deposition_steps},
                                           {"loading_steps", p.loading_steps}}}});
          } catch (const dem::GuardStop& e) {
            return distribute::to_bytes({{"stop", e.what()}, {"row", {{"seed", s.seed}, {"stop_message", e.what()}}}});
          }
        },
        [&](std::size_t done, std::size_t total) { bar.update(static_cast<double>(done) / static_cast<double>(total)); });
    bar.finish();
    std::vector<std::string> texts(n), stops(n);
    std::vector<nlohmann::json> rows(n);
    for (std::size_t i = 0; i < n; ++i) {
      const nlohmann::json j = distribute::from_bytes(bytes[i]);
      rows[i] = j.at("row");
      if (j.contains("stop")) stops[i] = j.at("stop").get<std::string>();
      else texts[i] = j.at("text").get<std::string>();
    }
    std::size_t failed = 0;
    std::string first_stop;
    for (std::size_t i = 0; i < n; ++i) {
      if (stops[i].empty()) {
        out->write(rows[i]["file"].get<std::string>(), texts[i]);
      } else {
        std::fprintf(stderr, "packing %zu (seed %llu) stopped: %s\n", i,
                     static_cast<unsigned long long>(scene.seed + i), stops[i].c_str());
        if (failed++ == 0) first_stop = stops[i];
      }
    }
    const nlohmann::json summary = {{"scene", dem::to_json(scene)},
                                    {"packings", rows},
                                    {"failed", failed},
                                    {"ranks", distribute::ranks()},
                                    {"threads", o->threads}};
    out->write("prepare.json", summary.dump(2) + "\n");
    out->commit();
    if (o->json) std::printf("%s\n", summary.dump(2).c_str());
    else if (!o->quiet) std::fprintf(stderr, "wrote %zu packings to %s/ (ranks: %d, threads: %d)\n", n - failed, o->out.c_str(),
                                   distribute::ranks(), o->threads);
    if (failed > 0)
      throw NumericalError(fmt::format("{} of {} packings stopped on a stability guard and were not written (see "
                                       "prepare.json); first: {}",
                                       failed, n, first_stop));
  });
}

}  // namespace swelldem::cli
