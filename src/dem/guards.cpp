// The stability guards and their messages (see guards.hpp).
#include "swelldem/dem/guards.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/format.h>

namespace swelldem::dem {

void check_guards(Oedometer& o, bool full) {
  const Scene& scene = o.scene;
  const Engine& engine = o.engine;
  const Growth& growth = o.growth;
  const ContactStats& s = engine.stats();
  const long step = engine.step_count();
  // Built only when a guard fires: this function runs after every step.
  auto where_text = [&] { return fmt::format("step {} ({} phase, x = {:.4g})", step, to_string(o.phase), growth.x()); };
  if (!(s.max_overlap_ratio <= scene.overlap_guard)) {
    const long i = s.max_overlap_particle;
    if (std::isfinite(s.max_overlap_ratio) && engine.first_non_finite() < 0) {
      // Which cause? A static load pushes overlaps up gradually, so the guard fires just above its
      // value; a time step too large for the stiffness jumps past it, or fires with no load at all.
      const auto& p = engine.particles();
      const double m_min = *std::min_element(p.m.begin(), p.m.end());
      const double omega_dt = engine.dt() * std::sqrt(s.kn_max / m_min);  // stiffest contact's omega * dt
      const bool dynamic = !engine.plate().active || s.max_overlap_ratio > 1.5 * scene.overlap_guard || omega_dt > 1.0;
      const std::string head = fmt::format("{}: the overlap of particle {} reached {:.3g} of its radius (guard: "
                                           "overlap_guard = {})",
                                           where_text(), i, s.max_overlap_ratio, scene.overlap_guard);
      if (dynamic)
        throw GuardStop(fmt::format(
            "{}. Likely cause: time step too large (dt_safety = {}, dt = {:.3g} s, omega dt = {:.3g} for the stiffest "
            "contact): the particles jump into each other within a step; lower dt_safety.",
            head, scene.dt_safety, engine.dt(), omega_dt));
      throw GuardStop(fmt::format(
          "{}. Likely cause: load too high for the softened stiffness (F = {} N, particle stiffness now k = {:.4g} = "
          "{:.3g} k0). Lower the force, raise beta_k, or raise overlap_guard if such overlaps are acceptable.",
          head, scene.force, p.k[std::size_t(i)], growth.stiffness_ratio()));
    }
  }
  if (!full) return;
  if (const long i = engine.first_non_finite(); i >= 0)
    throw GuardStop(fmt::format(
        "{}: particle {} has a non-finite position or velocity (NaN/inf). Likely cause: time step too large "
        "(dt_safety = {}, dt = {:.3g} s) for the contact stiffness; lower dt_safety.",
        where_text(), i, scene.dt_safety, engine.dt()));
  const Measures m = engine.measure();
  // Swelling too fast for the load: the growth alone moves the particles apart at about
  // v_swell = h (dr/r per step) / dt (eq. 1: dr/r = alpha_r dx / (3 (1 + alpha_r x))), and when
  // that is no longer slow the packing is thrown apart by its own growth (real, but no longer an
  // oedometer test). A time step too large instead makes speeds grow without bound, far above it.
  const double x_now = growth.x();
  const double dr_over_r = growth.swelling().dlnr_dx(x_now) * growth.dx_per_step();
  const double v_swell = o.phase == Phase::swelling && engine.dt() > 0 ? engine.plate().y * dr_over_r / engine.dt() : 0.0;
  // The fastest swelling so far: a packing thrown early still flies when a guard fires later.
  o.max_swelling_speed = std::max(o.max_swelling_speed, v_swell);
  auto swelling_too_fast = [&](double v_fast) { return v_fast < 10.0 * o.max_swelling_speed; };
  auto too_fast = [&] {
    return fmt::format(
        "Likely cause: swelling too fast for the load: x grows by {:.3g} per step now, and the growth alone moved "
        "the particles apart at up to {:.3g} m/s, which throws the packing (F = {} N); raise steps (rate driver) "
        "or use driver = \"quasi_static\".",
        growth.dx_per_step(), o.max_swelling_speed, scene.force);
  };
  // The fastest particle, and the cause its speed points to (fast swelling or the time step).
  auto fastest = [&] {
    const long i = engine.fastest_particle();
    const auto& p = engine.particles();
    return std::pair{i, std::hypot(p.vx[std::size_t(i)], p.vy[std::size_t(i)])};
  };
  auto cause = [&](double v_fast, const char* what_dt_does) {
    return swelling_too_fast(v_fast) ? too_fast()
                                     : fmt::format("Likely cause: time step too large (dt_safety = {}, dt = {:.3g} s){}; "
                                                   "lower dt_safety.",
                                                   scene.dt_safety, engine.dt(), what_dt_does);
  };
  if (!std::isfinite(m.kinetic_energy) || m.kinetic_energy > o.energy_bound) {
    const auto [i, v_fast] = fastest();
    throw GuardStop(fmt::format(
        "{}: runaway kinetic energy {:.3g} J, more than the work all external loads can do over the box height "
        "({:.3g} J); fastest particle {} at {:.3g} m/s. {}",
        where_text(), m.kinetic_energy, o.energy_bound, i, v_fast, cause(v_fast, ": the integration is creating energy")));
  }
  // The packing is thrown apart: the plate rose more than twice as fast as swelling alone can
  // lift it (at constant packing fraction h/h0 = (1 + alpha_r x)^(2/3), eq. 1; an oedometer's
  // dilatancy is far smaller), so the curve would no longer be an oedometer curve.
  if (o.phase == Phase::swelling && engine.plate().active && o.h0 > 0) {
    const double dh = (engine.plate().y - o.h0) / o.h0, bound = 2.0 * std::pow(growth.swelling().volume_ratio(x_now), 2.0 / 3.0) - 1.0;
    if (dh > bound) {
      const auto [i, v_fast] = fastest();
      throw GuardStop(fmt::format(
          "{}: the packing is thrown apart: dh/h0 = {:.3g}, more than twice the rise of free swelling "
          "(2 (1 + alpha_r x)^(2/3) - 1 = {:.3g}); fastest particle {} at {:.3g} m/s. {}",
          where_text(), dh, bound, i, v_fast, cause(v_fast, "")));
    }
  }
  if (engine.plate().active) {
    const double d_max = scene.d_max * growth.radius_ratio();
    if (m.plate_gap > d_max || engine.plate().y < 0.0) {
      // Highest particle: the one the plate lost.
      const auto& p = engine.particles();
      long top = 0;
      for (std::size_t i = 1; i < p.size(); ++i)
        if (p.y[i] + p.r[i] > p.y[std::size_t(top)] + p.r[std::size_t(top)]) top = long(i);
      throw GuardStop(fmt::format(
          "{}: the top plate left the packing (plate at {:.4g} m, {:.3g} m above the highest particle {}, plate "
          "velocity {:.3g} m/s). Likely cause: the packing was thrown apart (time step too large, dt_safety = {}) "
          "or particles escaped the box under a load too high for the softened stiffness (F = {} N).",
          where_text(), engine.plate().y, m.plate_gap, top, engine.plate().v, scene.dt_safety, scene.force));
    }
  }
}

}  // namespace swelldem::dem
