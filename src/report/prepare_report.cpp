#include "swelldem/report/prepare_report.hpp"

#include "swelldem/dem/packing_file.hpp"

namespace swelldem::report {

nlohmann::json prepare_json(const dem::Scene& scene, const std::vector<PreparedPacking>& packings, int ranks,
                            int threads) {
  nlohmann::json rows = nlohmann::json::array();
  std::size_t failed = 0;
  for (const PreparedPacking& p : packings) {
    if (!p.complete()) {
      ++failed;
      rows.push_back({{"seed", p.seed}, {"stop_message", p.stop_message}});
      continue;
    }
    rows.push_back({{"seed", p.seed},
                    {"file", p.file},
                    {"h0", p.h0},
                    {"deposition_steps", p.deposition_steps},
                    {"loading_steps", p.loading_steps}});
  }
  return {{"scene", dem::to_json(scene)}, {"packings", rows}, {"failed", failed}, {"ranks", ranks}, {"threads", threads}};
}

void write_prepared(const io::OutputDir& out, const std::vector<PreparedPacking>& packings,
                    const nlohmann::json& summary) {
  for (const PreparedPacking& p : packings)
    if (p.complete()) out.write(p.file, p.text);
  out.write("prepare.json", summary.dump(2) + "\n");
}

}  // namespace swelldem::report
