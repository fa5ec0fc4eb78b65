#include "swelldem/report/compare_report.hpp"

#include <cmath>

#include <fmt/format.h>

#include "swelldem/report/plot.hpp"

namespace swelldem::report {

nlohmann::json to_json(const CompareResult& r) {
  nlohmann::json j;
  j["rmse"] = r.rmse;
  j["mae"] = r.mae;
  j["max_abs"] = r.max_abs;
  j["bias"] = r.bias;
  j["r2"] = std::isfinite(r.r2) ? nlohmann::json(r.r2) : nlohmann::json(nullptr);
  j["n_points"] = r.points.size();
  j["n_excluded"] = r.excluded.size();
  j["residual_definition"] = "predicted - measured";
  j["interpolation"] = "linear in x between predicted points; no extrapolation";
  nlohmann::json ex = nlohmann::json::array();
  for (const auto& e : r.excluded) ex.push_back({{"line", e.line}, {"x", e.x}, {"reason", e.reason}});
  j["excluded"] = ex;
  if (r.has_time) {
    j["tau"] = r.tau;
    j["tau_fitted"] = r.tau_fitted;
    if (r.tau_fitted) j["tau_se"] = std::isfinite(r.tau_se) ? nlohmann::json(r.tau_se) : nlohmann::json(nullptr);
    j["x_max"] = r.x_max;
    j["time_unit"] = "s";
  }
  return j;
}

namespace {
// R2 compares with the measured curve's spread; a flat measured curve has none, and R2 is undefined.
std::string r2_text(double r2, const char* format) {
  return std::isfinite(r2) ? fmt::format(fmt::runtime(format), r2) : "undefined (the measured curve is flat)";
}
}  // namespace

std::string compare_text(const CompareResult& r) {
  std::string s = "measured vs predicted dh/h0 (residual = predicted - measured)\n";
  if (r.has_time)
    s += fmt::format("  time -> x by eq. 3: x_max = {:.4g}, tau = {:.6g} s{}\n", r.x_max, r.tau,
                     r.tau_fitted ? fmt::format(" (fitted, se {:.3g} s)", r.tau_se) : " (given)");
  s += fmt::format("  points {:6d}   excluded {:d} (outside the predicted x range)\n", r.points.size(),
                   r.excluded.size());
  s += fmt::format("  RMSE   {:10.4g}\n  MAE    {:10.4g}\n  max    {:10.4g}\n  bias   {:10.4g}\n  R2     {}\n",
                   r.rmse, r.mae, r.max_abs, r.bias, r2_text(r.r2, "{:10.4g}"));
  return s;
}

std::string residuals_csv(const CompareResult& r) {
  std::string s = r.has_time ? "line,time_s,x,measured,predicted,residual\n" : "line,x,measured,predicted,residual\n";
  for (const auto& p : r.points) {
    s += fmt::format("{},", p.line);
    if (r.has_time) s += fmt::format("{:.10g},", p.time);
    s += fmt::format("{:.10g},{:.10g},{:.10g},{:.10g}\n", p.x, p.measured, p.predicted, p.residual);
  }
  return s;
}

void plot_compare(const std::filesystem::path& out, const CompareResult& r, const PredictedCurve& predicted,
                  const Band* band, const std::string& title) {
  std::vector<std::vector<double>> meas, pred, res, bnd;
  for (const auto& p : r.points) {
    meas.push_back({p.x, p.measured});
    res.push_back({p.x, p.residual});
  }
  for (std::size_t i = 0; i < predicted.x.size(); ++i) pred.push_back({predicted.x[i], predicted.dh_h0[i]});
  if (band)
    for (std::size_t i = 0; i < band->x.size(); ++i) bnd.push_back({band->x[i], band->lo[i], band->hi[i]});
  std::string body = datablock("meas", meas) + datablock("pred", pred) + datablock("res", res);
  if (band) body += datablock("band", bnd);
  const std::string head =
      title.empty() ? fmt::format("RMSE = {:.3g}, bias = {:.3g}, R^2 = {}, n = {}", r.rmse, r.bias, r2_text(r.r2, "{:.3g}"),
                                  r.points.size())
                    : title;
  body += "set multiplot layout 2,1 margins 0.1,0.97,0.1,0.92 spacing 0,0.08\n";
  body += fmt::format("set title {}\nset ylabel '{{/Symbol D}}h/h_0'\nset grid\nset key top left\nunset xlabel\n",
                      quote(head));
  body += "plot ";
  if (band) body += fmt::format("$band u 1:2:3 w filledcurves fc rgb '#c6dbef' fs solid 0.7 t {}, ", quote(band->label));
  body +=
      "$pred u 1:2 w l lw 2.5 lc rgb '#1f4e9c' t 'predicted (DEM)', "
      "$meas u 1:2 w p pt 7 ps 0.6 lc rgb '#c0392b' t 'measured'\n";
  body +=
      "set title ''\nset xlabel 'x'\nset ylabel 'residual'\nset key off\n"
      "plot 0 w l lc rgb '#888888' dt 2, $res u 1:2 w p pt 7 ps 0.5 lc rgb '#c0392b'\n"
      "unset multiplot\n";
  render(out, body, 900, 800);
}

}  // namespace swelldem::report
