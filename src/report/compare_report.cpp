#include "swelldem/report/compare_report.hpp"

#include <cmath>

#include <fmt/format.h>

#include "swelldem/report/json_number.hpp"
#include "swelldem/report/plot.hpp"

namespace swelldem::report {

nlohmann::json to_json(const CompareResult& r) {
  nlohmann::json j;
  j["rmse"] = r.rmse;
  j["mae"] = r.mae;
  j["max_abs"] = r.max_abs;
  j["bias"] = r.bias;
  j["r2"] = number_or_null(r.r2);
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
    if (r.tau_fitted) j["tau_se"] = number_or_null(r.tau_se);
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

namespace {

// Eq. 3 solved for t, t = -tau ln(1 - x / x_max): the curve (x, y) against the time since the
// swelling start in hours, where it is reached (0 <= x < x_max).
std::vector<std::vector<double>> in_hours(const CompareResult& r, const std::vector<double>& x,
                                          const std::vector<double>& y) {
  std::vector<std::vector<double>> rows;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (x[i] >= 0.0 && x[i] < r.x_max) rows.push_back({-r.tau * std::log(1.0 - x[i] / r.x_max) / 3600.0, y[i]});
  return rows;
}

}  // namespace

std::string before_t0_panel(const CompareResult& r, const std::vector<double>& x, const std::vector<double>& y,
                            const std::string& label) {
  std::vector<std::vector<double>> before, after;
  for (std::size_t i = 0; i < r.before_time.size(); ++i) before.push_back({r.before_time[i] / 3600.0, r.before_measured[i]});
  for (const auto& p : r.points) after.push_back({p.time / 3600.0, p.measured});
  const auto curve = in_hours(r, x, y);
  std::string s = datablock("before", before) + datablock("after", after);
  if (!curve.empty()) s += datablock("intime", curve);
  const double t_lo = r.before_time.front() / 3600.0, t_hi = r.points.empty() ? 0.0 : r.points.back().time / 3600.0;
  s += fmt::format("set xrange [{:.10g}:{:.10g}]\n", 1.05 * t_lo, t_hi + 0.1 * (t_hi - t_lo));  // the readings' span
  s += "set title 'against the time since the swelling start t_0: the readings before t_0 are left out of the "
       "comparison'\nset xlabel 't - t_0 [h]'\nset ylabel '{/Symbol D}h/h_0'\nset key on top left\n"
       "set arrow 9 from 0, graph 0 to 0, graph 1 nohead dt 3 lc rgb '#555555'\nplot ";
  if (!curve.empty()) s += fmt::format("$intime u 1:2 w l lw 2 lc rgb '#1f4e9c' t {}, ", quote(label));
  s += "$after u 1:2 w p pt 7 ps 0.6 lc rgb '#c0392b' t 'measured (compared)', "
       "$before u 1:2 w p pt 6 ps 0.8 lc rgb '#7f7f7f' t 'measured before t_0 (left out)'\nunset arrow 9\n";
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
  const bool before = r.has_time && !r.before_time.empty();  // a logger's readings before t0: a third panel
  body += before ? "set multiplot layout 3,1 margins 0.1,0.97,0.07,0.95 spacing 0,0.09\n"
                 : "set multiplot layout 2,1 margins 0.1,0.97,0.1,0.92 spacing 0,0.08\n";
  body += fmt::format("set title {}\nset ylabel '{{/Symbol D}}h/h_0'\nset grid\nset key top left\nunset xlabel\n",
                      quote(head));
  body += "plot ";
  if (band) body += fmt::format("$band u 1:2:3 w filledcurves fc rgb '#c6dbef' fs solid 0.7 t {}, ", quote(band->label));
  body +=
      "$pred u 1:2 w l lw 2.5 lc rgb '#1f4e9c' t 'predicted (DEM)', "
      "$meas u 1:2 w p pt 7 ps 0.6 lc rgb '#c0392b' t 'measured'\n";
  body +=
      "set title ''\nset xlabel 'x'\nset ylabel 'residual'\nset key off\n"
      "plot 0 w l lc rgb '#888888' dt 2, $res u 1:2 w p pt 7 ps 0.5 lc rgb '#c0392b'\n";
  if (before) body += before_t0_panel(r, predicted.x, predicted.dh_h0, "predicted (DEM)");
  body += "unset multiplot\n";
  render(out, body, 900, before ? 1150 : 800);
}

}  // namespace swelldem::report
