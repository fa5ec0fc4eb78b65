// run_oedometer and swell: the phases in order, the guard stop turned into complete = false.
#include "swelldem/dem/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "swelldem/dem/drivers.hpp"
#include "swelldem/dem/guards.hpp"
#include "swelldem/dem/recorder.hpp"

namespace swelldem::dem {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Peak, final point and the swelling phase's dt range (mean dt between recorded points).
void summarise(RunResult& r) {
  for (const auto& p : r.curve) {
    if (p.dh_h0 > r.peak_dh_h0 || &p == &r.curve.front()) {
      r.peak_dh_h0 = p.dh_h0;
      r.peak_x = p.x;
    }
  }
  if (!r.curve.empty()) {
    r.final_dh_h0 = r.curve.back().dh_h0;
    r.final_x = r.curve.back().x;
  }
  r.dt_min = std::numeric_limits<double>::infinity();
  r.dt_max = 0;
  for (std::size_t i = 1; i < r.curve.size(); ++i) {
    const auto& a = r.curve[i - 1];
    const auto& b = r.curve[i];
    if (b.step > a.step) {
      const double dt = (b.t - a.t) / static_cast<double>(b.step - a.step);
      r.dt_min = std::min(r.dt_min, dt);
      r.dt_max = std::max(r.dt_max, dt);
    }
  }
  if (!std::isfinite(r.dt_min)) r.dt_min = 0;
}

// The swelling phase on a packing that fits the scene.
void swelling_phase(const Packing& p, const Scene& scene, const RunOptions& options, RunResult& result) {
  Oedometer o = make_oedometer(scene, p.loaded, p.cloud_height);
  o.h0 = p.h0;
  o.phase = Phase::swelling;
  o.engine.set_threads(options.threads);
  o.engine.evaluate_forces();  // the contact statistics the first increment reads
  result.h0 = p.h0;
  result.plate_mass = o.engine.plate().mass;
  const long before = o.engine.step_count(), builds = o.engine.neighbour_builds();
  try {
    Recorder rec(o, result, options);
    rec.after_step(0, 0.0, true);  // x = 0, dh/h0 = 0
    rec.snapshot(0);
    make_driver(scene.driver)->run(o, rec);
    result.complete = true;
  } catch (const GuardStop& stop) {
    result.stop_message = stop.what();
    result.stop_guard = stop.guard();
    result.stop_cause = stop.cause();
  }
  result.swelling_steps = o.engine.step_count() - before;
  result.neighbour_builds = o.engine.neighbour_builds() - builds;
}

}  // namespace

RunResult swell(const Packing& packing, const Scene& scene, const RunOptions& options) {
  validate(scene);
  const auto start = std::chrono::steady_clock::now();
  RunResult result;
  result.tau = static_cast<double>(scene.steps) / std::log(1.0 / (1.0 - scene.x_end_fraction));
  result.deposition_steps = packing.deposition_steps;
  try {
    const Packing p = packing_for(packing, scene, options.progress);
    result.packing_reloaded = !differing_keys(packing.scene, scene, KeyStage::loading).empty();
    result.loading_steps = p.loading_steps;
    swelling_phase(p, scene, options, result);
  } catch (const GuardStop& stop) {  // the loading under the scene's keys failed
    result.stop_message = stop.what();
    result.stop_guard = stop.guard();
    result.stop_cause = stop.cause();
  }
  result.steps = result.deposition_steps + result.loading_steps + result.swelling_steps;
  summarise(result);
  result.wall_s = seconds_since(start);
  result.particle_steps_per_s =
      result.wall_s > 0 ? static_cast<double>(result.steps) * scene.n_particles / result.wall_s : 0.0;
  return result;
}

RunResult run_oedometer(const Scene& scene, const RunOptions& options) {
  validate(scene);
  const auto start = std::chrono::steady_clock::now();
  RunResult result;
  try {
    result = swell(prepare(scene, options.progress), scene, options);
  } catch (const GuardStop& stop) {  // the preparation failed
    result.stop_message = stop.what();
    result.stop_guard = stop.guard();
    result.stop_cause = stop.cause();
  }
  result.wall_s = seconds_since(start);
  result.particle_steps_per_s =
      result.wall_s > 0 ? static_cast<double>(result.steps) * scene.n_particles / result.wall_s : 0.0;
  return result;
}

}  // namespace swelldem::dem
