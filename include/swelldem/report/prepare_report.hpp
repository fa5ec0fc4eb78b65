// report/prepare_report.hpp — how a set of prepared packings leaves the program: one
// packing_<seed>.json per complete packing and prepare.json, the summary (the scene, one row per
// seed with its file, h0 and step counts or the guard's message, how many failed, ranks, threads).
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "swelldem/io/output.hpp"
#include "swelldem/workflow/prepare.hpp"

namespace swelldem::report {

nlohmann::json prepare_json(const dem::Scene& scene, const std::vector<PreparedPacking>& packings, int ranks,
                            int threads);
// Writes every complete packing's file and prepare.json (`summary`) into `out` (not committed).
void write_prepared(const io::OutputDir& out, const std::vector<PreparedPacking>& packings,
                    const nlohmann::json& summary);

}  // namespace swelldem::report
