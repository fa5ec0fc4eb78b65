#include "swelldem/workflow/prepare.hpp"

#include "swelldem/dem/guards.hpp"
#include "swelldem/dem/packing_file.hpp"
#include "swelldem/dem/preparation.hpp"

namespace swelldem {
namespace {

// One packing as it crosses between ranks: its file's text and figures, or the guard's message.
std::string prepare_one(const dem::Scene& s, const dem::Progress& run_progress) {
  try {
    const dem::Packing p = dem::prepare(s, run_progress);
    return distribute::to_bytes({{"text", dem::packing_json(p)},
                                 {"h0", p.h0},
                                 {"deposition_steps", p.deposition_steps},
                                 {"loading_steps", p.loading_steps}});
  } catch (const dem::GuardStop& e) {
    return distribute::to_bytes({{"stop", e.what()}});
  }
}

}  // namespace

std::vector<PreparedPacking> prepare_packings(const dem::Scene& scene, std::size_t count, int threads,
                                              const distribute::Done& progress, const dem::Progress& run_progress) {
  const auto bytes = distribute::run_members(
      count, threads,
      [&](std::size_t i) {
        dem::Scene s = scene;
        s.seed = scene.seed + i;
        return prepare_one(s, run_progress);
      },
      progress);
  std::vector<PreparedPacking> out(count);
  for (std::size_t i = 0; i < count; ++i) {
    const nlohmann::json j = distribute::from_bytes(bytes[i]);
    PreparedPacking& p = out[i];
    p.seed = scene.seed + i;
    p.file = dem::packing_file_name(p.seed);
    if (j.contains("stop")) {
      p.stop_message = j.at("stop").get<std::string>();
      continue;
    }
    p.text = j.at("text").get<std::string>();
    p.h0 = j.at("h0").get<double>();
    p.deposition_steps = j.at("deposition_steps").get<long>();
    p.loading_steps = j.at("loading_steps").get<long>();
  }
  return out;
}

}  // namespace swelldem
