// report/compare_report.hpp — how a comparison leaves the program: the JSON
// summary, residuals.csv and compare.png (measured and predicted against x,
// residuals below, and the ensemble's 95 % band when there is one).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "swelldem/compare/compare.hpp"

namespace swelldem::report {

// Pointwise band of Δh/h0(x), e.g. the 2.5 and 97.5 % quantiles of an ensemble.
struct Band {
  std::vector<double> x, lo, hi;
  std::string label = "95 % band";
};

nlohmann::json to_json(const CompareResult& result);
std::string compare_text(const CompareResult& result);
// Columns: line, time_s (when a time axis), x, measured, predicted, residual
std::string residuals_csv(const CompareResult& result);
// Measured against predicted over x, residuals below; for a logger file with readings before the
// swelling start t0 (result.before_time), a third panel against the time since t0 in hours: those
// readings (marked as left out of the comparison), the compared ones and the prediction mapped
// to time by eq. 3.
void plot_compare(const std::filesystem::path& out, const CompareResult& result, const PredictedCurve& predicted,
                  const Band* band = nullptr, const std::string& title = "");
// That third panel (gnuplot commands inside a multiplot): the curve (x, y) mapped to time by eq. 3
// with the result's tau and x_max, drawn with `label`.
std::string before_t0_panel(const CompareResult& result, const std::vector<double>& x, const std::vector<double>& y,
                            const std::string& label);

}  // namespace swelldem::report
