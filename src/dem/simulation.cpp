// run_oedometer: the phases in order, the guard stop turned into complete = false, and the outputs.
#include "swelldem/dem/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "swelldem/dem/drivers.hpp"
#include "swelldem/report/plot.hpp"
#include "swelldem/report/progress.hpp"

namespace swelldem::dem {

RunResult run_oedometer(const Scene& scene, const RunOptions& options) {
  validate(scene);
  const auto start = std::chrono::steady_clock::now();
  RunResult result;
  auto driver = make_driver(scene);
  auto o = build_oedometer(scene);
  result.plate_mass = o->engine.plate().mass;
  result.tau = static_cast<double>(scene.steps) / std::log(1.0 / (1.0 - scene.x_end_fraction));
  report::Progress bar("simulate", options.quiet);
  std::string phase_label;
  auto progress = [&](double fraction) {
    bar.update(fraction, fmt::format("{}  step {}  dt {:.3g} s  x {:.4f}", o->phase, o->engine.step_count(),
                                     o->engine.dt(), o->growth.x()));
  };
  result.dt_min = std::numeric_limits<double>::infinity();
  result.dt_max = 0;
  try {
    result.deposition_steps = deposit(*o, progress);
    result.loading_steps = load_plate(*o, progress);
    result.h0 = o->h0;
    o->phase = "swelling";
    Recorder rec(*o, result, options, progress);
    rec.after_step(0, 0.0, true);  // x = 0, dh/h0 = 0
    rec.snapshot(0);
    const long before = o->engine.step_count();
    // dt range over the swelling phase: sampled at the recorded points.
    driver->run(*o, rec);
    result.swelling_steps = o->engine.step_count() - before;
    result.complete = true;
  } catch (const GuardStop& stop) {
    result.complete = false;
    result.stop_message = stop.what();
  }
  bar.finish();
  result.steps = o->engine.step_count();
  if (!result.complete && result.h0 > 0)
    result.swelling_steps = result.steps - result.deposition_steps - result.loading_steps;
  result.neighbour_builds = o->engine.neighbour_builds();
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.particle_steps_per_s =
      result.wall_s > 0 ? static_cast<double>(result.steps) * scene.n_particles / result.wall_s : 0.0;
  for (const auto& p : result.curve) {
    if (p.dh_h0 > result.peak_dh_h0 || &p == &result.curve.front()) {
      result.peak_dh_h0 = p.dh_h0;
      result.peak_x = p.x;
    }
  }
  if (!result.curve.empty()) {
    result.final_dh_h0 = result.curve.back().dh_h0;
    result.final_x = result.curve.back().x;
  }
  if (result.curve.size() >= 2) {
    for (std::size_t i = 1; i < result.curve.size(); ++i) {
      const auto& a = result.curve[i - 1];
      const auto& b = result.curve[i];
      if (b.step > a.step) {
        // mean dt between records
        const double dt = (b.t - a.t) / static_cast<double>(b.step - a.step);
        result.dt_min = std::min(result.dt_min, dt);
        result.dt_max = std::max(result.dt_max, dt);
      }
    }
  }
  if (!std::isfinite(result.dt_min)) result.dt_min = 0;
  return result;
}

std::string curve_csv(const RunResult& r) {
  std::string s = "step,t,x,h,dh_h0,kinetic_energy,unbalanced_force,max_overlap_ratio,coordination\n";
  for (const auto& p : r.curve)
    s += fmt::format("{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", p.step, p.t, p.x, p.h,
                     p.dh_h0, p.kinetic_energy, p.unbalanced_force, p.max_overlap_ratio, p.coordination);
  return s;
}

nlohmann::json summary_json(const Scene& scene, const RunResult& r) {
  nlohmann::json j;
  j["complete"] = r.complete;
  j["stop_message"] = r.complete ? nlohmann::json(nullptr) : nlohmann::json(r.stop_message);
  j["h0"] = r.h0;
  j["peak_dh_h0"] = r.peak_dh_h0;
  j["peak_x"] = r.peak_x;
  j["final_dh_h0"] = r.final_dh_h0;
  j["final_x"] = r.final_x;
  j["steps"] = r.steps;
  j["swelling_steps"] = r.swelling_steps;
  j["deposition_steps"] = r.deposition_steps;
  j["loading_steps"] = r.loading_steps;
  j["wall_s"] = r.wall_s;
  j["particle_steps_per_s"] = r.particle_steps_per_s;
  j["curve_points"] = r.curve.size();
  j["plate_mass"] = r.plate_mass;
  j["tau_steps"] = r.tau;
  j["dt_min"] = r.dt_min;
  j["dt_max"] = r.dt_max;
  j["neighbour_builds"] = r.neighbour_builds;
  j["unconverged_increments"] = r.unconverged_increments;
  j["force"] = scene.force;
  j["scene"] = to_json(scene);
  return j;
}

void plot_curve(const std::filesystem::path& png, const RunResult& r) {
  std::vector<std::vector<double>> rows;
  for (const auto& p : r.curve) rows.push_back({p.x, p.dh_h0});
  if (rows.empty()) rows.push_back({0.0, 0.0});
  std::string body = report::datablock("curve", rows);
  const double x_end = rows.back()[0] > 0 ? rows.back()[0] : 1.0;
  body += fmt::format(
      "set title {}\nset xlabel 'x'\nset ylabel '{{/Symbol D}}h/h_0'\nset grid\nset key top left\n"
      "set xrange [0:{:.10g}]\n"
      "plot $curve u 1:2 w lp pt 7 ps 0.4 lw 2 lc rgb '#1f4e9c' t 'DEM', "
      "(1+x)**(2.0/3.0)-1 w l dt 2 lc rgb '#888888' t '(1+x)^{{2/3}} - 1 (free swelling guide)'\n",
      report::quote(r.complete ? "DEM oedometer: {/Symbol D}h/h_0 against x"
                               : "DEM oedometer (INCOMPLETE: stopped by a guard)"),
      x_end);
  report::render(png, body);
}

}  // namespace swelldem::dem
