// The stability guards and their messages (see guards.hpp).
#include "swelldem/dem/guards.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/format.h>

namespace swelldem::dem {

std::string_view to_string(Guard guard) {
  switch (guard) {
    case Guard::none: return "none";
    case Guard::overlap: return "overlap";
    case Guard::non_finite: return "non_finite";
    case Guard::kinetic_energy: return "kinetic_energy";
    case Guard::thrown_apart: return "thrown_apart";
    case Guard::plate_left: return "plate_left";
    case Guard::not_settled: return "not_settled";
  }
  return "?";
}

std::string_view to_string(Cause cause) {
  switch (cause) {
    case Cause::none: return "none";
    case Cause::time_step: return "time_step";
    case Cause::load: return "load";
    case Cause::swelling_rate: return "swelling_rate";
    case Cause::time_step_or_load: return "time_step_or_load";
    case Cause::settling: return "settling";
  }
  return "?";
}

namespace {

// Where a guard fired; built only when one does (the guards run after every step).
std::string where_text(const Oedometer& o) {
  return fmt::format("step {} ({} phase, x = {:.4g})", o.engine.step_count(), to_string(o.phase), o.growth.x());
}

void check_overlap(const Oedometer& o) {
  const Scene& scene = o.scene;
  const Engine& engine = o.engine;
  const ContactStats& s = engine.stats();
  if (s.max_overlap_ratio <= scene.overlap_guard) return;
  if (!std::isfinite(s.max_overlap_ratio) || engine.first_non_finite() >= 0) return;  // the full check names it
  const long i = s.max_overlap_particle;
  // Which cause? A static load pushes overlaps up gradually, so the guard fires just above its
  // value; a time step too large for the stiffness jumps past it, or fires with no load at all.
  const auto& p = engine.particles();
  const double m_min = *std::min_element(p.m.begin(), p.m.end());
  const double omega_dt = engine.dt() * std::sqrt(s.kn_max / m_min);  // stiffest contact's omega * dt
  const bool dynamic = !engine.plate().active || s.max_overlap_ratio > 1.5 * scene.overlap_guard || omega_dt > 1.0;
  const std::string head = fmt::format("{}: the overlap of particle {} reached {:.3g} of its radius (guard: "
                                       "overlap_guard = {})",
                                       where_text(o), i, s.max_overlap_ratio, scene.overlap_guard);
  if (dynamic)
    throw GuardStop(Guard::overlap, Cause::time_step,
                    fmt::format("{}. Likely cause: time step too large (dt_safety = {}, dt = {:.3g} s, omega dt = "
                                "{:.3g} for the stiffest contact): the particles jump into each other within a "
                                "step; lower dt_safety.",
                                head, scene.dt_safety, engine.dt(), omega_dt));
  throw GuardStop(Guard::overlap, Cause::load,
                  fmt::format("{}. Likely cause: load too high for the softened stiffness (F = {} N, particle "
                              "stiffness now k = {:.4g} = {:.3g} k0). Lower the force, raise beta_k, or raise "
                              "overlap_guard if such overlaps are acceptable.",
                              head, scene.force, p.k[std::size_t(i)], o.growth.stiffness_ratio()));
}

void check_finite(const Oedometer& o) {
  if (const long i = o.engine.first_non_finite(); i >= 0)
    throw GuardStop(Guard::non_finite, Cause::time_step,
                    fmt::format("{}: particle {} has a non-finite position or velocity (NaN/inf). Likely cause: "
                                "time step too large (dt_safety = {}, dt = {:.3g} s) for the contact stiffness; "
                                "lower dt_safety.",
                                where_text(o), i, o.scene.dt_safety, o.engine.dt()));
}

// The fastest particle and its speed, and the cause that speed points to: swelling too fast for
// the load when it is within 10 times the fastest growth-driven speed so far, else the time step.
struct Fastest {
  long particle;
  double speed;
  Cause cause;
  std::string text;  // "Likely cause: ..."
};
Fastest fastest(const Oedometer& o, const char* what_dt_does) {
  const Engine& engine = o.engine;
  const long i = engine.fastest_particle();
  const auto& p = engine.particles();
  const std::size_t f = static_cast<std::size_t>(i);
  const double v_fast = p.dimension == 3 ? std::hypot(p.vx[f], p.vy[f], p.vz[f]) : std::hypot(p.vx[f], p.vy[f]);
  if (v_fast < 10.0 * o.max_swelling_speed)
    return {i, v_fast, Cause::swelling_rate,
            fmt::format("Likely cause: swelling too fast for the load: x grows by {:.3g} per step now, and the "
                        "growth alone moved the particles apart at up to {:.3g} m/s, which throws the packing "
                        "(F = {} N); raise steps (rate driver) or use driver = \"quasi_static\".",
                        o.growth.dx_per_step(), o.max_swelling_speed, o.scene.force)};
  return {i, v_fast, Cause::time_step,
          fmt::format("Likely cause: time step too large (dt_safety = {}, dt = {:.3g} s){}; lower dt_safety.",
                      o.scene.dt_safety, engine.dt(), what_dt_does)};
}

void check_energy(const Oedometer& o, const Measures& m) {
  if (std::isfinite(m.kinetic_energy) && m.kinetic_energy <= o.energy_bound) return;
  const Fastest f = fastest(o, ": the integration is creating energy");
  throw GuardStop(Guard::kinetic_energy, f.cause,
                  fmt::format("{}: runaway kinetic energy {:.3g} J, more than the work all external loads can do "
                              "over the box height ({:.3g} J); fastest particle {} at {:.3g} m/s. {}",
                              where_text(o), m.kinetic_energy, o.energy_bound, f.particle, f.speed, f.text));
}

// The packing is thrown apart: the plate rose more than twice as fast as swelling alone can
// lift it (at constant packing fraction h/h0 = (1 + alpha_r x)^(2/3), eq. 1; an oedometer's
// dilatancy is far smaller), so the curve would no longer be an oedometer curve.
void check_thrown_apart(const Oedometer& o) {
  const Engine& engine = o.engine;
  if (!(o.phase == Phase::swelling && engine.plate().active && o.h0 > 0)) return;
  const double dh = (engine.plate().y - o.h0) / o.h0;
  const double bound = 2.0 * std::pow(o.growth.swelling().volume_ratio(o.growth.x()), 2.0 / 3.0) - 1.0;
  if (!(dh > bound)) return;
  const Fastest f = fastest(o, "");
  throw GuardStop(Guard::thrown_apart, f.cause,
                  fmt::format("{}: the packing is thrown apart: dh/h0 = {:.3g}, more than twice the rise of free "
                              "swelling (2 (1 + alpha_r x)^(2/3) - 1 = {:.3g}); fastest particle {} at {:.3g} m/s. {}",
                              where_text(o), dh, bound, f.particle, f.speed, f.text));
}

void check_plate(const Oedometer& o, const Measures& m) {
  const Engine& engine = o.engine;
  if (!engine.plate().active) return;
  const double d_max = o.scene.d_max * o.growth.radius_ratio();
  if (!(m.plate_gap > d_max || engine.plate().y < 0.0)) return;
  // Highest particle: the one the plate lost.
  const auto& p = engine.particles();
  long top = 0;
  for (std::size_t i = 1; i < p.size(); ++i)
    if (p.y[i] + p.r[i] > p.y[std::size_t(top)] + p.r[std::size_t(top)]) top = long(i);
  throw GuardStop(Guard::plate_left, Cause::time_step_or_load,
                  fmt::format("{}: the top plate left the packing (plate at {:.4g} m, {:.3g} m above the highest "
                              "particle {}, plate velocity {:.3g} m/s). Likely cause: the packing was thrown apart "
                              "(time step too large, dt_safety = {}) or particles escaped the box under a load too "
                              "high for the softened stiffness (F = {} N).",
                              where_text(o), engine.plate().y, m.plate_gap, top, engine.plate().v, o.scene.dt_safety,
                              o.scene.force));
}

}  // namespace

void check_guards(Oedometer& o, bool full) {
  check_overlap(o);
  if (!full) return;
  check_finite(o);
  const Measures m = o.engine.measure();
  // Swelling too fast for the load: the growth alone moves the particles apart at about
  // v_swell = h (dr/r per step) / dt (eq. 1: dr/r = alpha_r dx / (3 (1 + alpha_r x))), and when
  // that is no longer slow the packing is thrown apart by its own growth (real, but no longer an
  // oedometer test). A time step too large instead makes speeds grow without bound, far above it.
  const Engine& engine = o.engine;
  const double dr_over_r = o.growth.swelling().dlnr_dx(o.growth.x()) * o.growth.dx_per_step();
  const double v_swell = o.phase == Phase::swelling && engine.dt() > 0 ? engine.plate().y * dr_over_r / engine.dt() : 0.0;
  // The fastest swelling so far: a packing thrown early still flies when a guard fires later.
  o.max_swelling_speed = std::max(o.max_swelling_speed, v_swell);
  check_energy(o, m);
  check_thrown_apart(o);
  check_plate(o, m);
}

}  // namespace swelldem::dem
