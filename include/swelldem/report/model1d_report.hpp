// report/model1d_report.hpp — how results of the 1D model leave the program:
// JSON summaries, CSV curves and gnuplot figures. Kept apart from model1d.hpp
// so the model stays free of I/O.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "swelldem/model1d.hpp"

namespace swelldem::report {

nlohmann::json to_json(const Model1dParams& params, const Model1dSummary& summary, double x_max);
std::string model1d_text(const Model1dParams& params, const Model1dSummary& summary, double x_max);
// Columns: x, eps_n, eps_swelling, eps_softening, deps_dx
std::string model1d_curve_csv(const std::vector<Model1dPoint>& curve);
void plot_model1d(const std::filesystem::path& out, const Model1dParams& params, const Model1dSummary& summary,
                  const std::vector<Model1dPoint>& curve);

// Columns: p_over_K0, gamma_K, regime, regime_code, peak_x, peak_eps, final_eps, p_hat_over_K0
std::string regime_map_csv(const std::vector<RegimeMapCell>& cells);
void plot_regime_map(const std::filesystem::path& out, const RegimeMapSpec& spec,
                     const std::vector<RegimeMapCell>& cells);

}  // namespace swelldem::report
