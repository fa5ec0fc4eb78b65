// Phases of an oedometer run (cloud, deposition, loading), the swelling drivers and the guards.
#include "swelldem/dem/drivers.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include <fmt/format.h>

#include "swelldem/io/output.hpp"
#include "swelldem/material.hpp"
#include "swelldem/random.hpp"

namespace swelldem::dem {

RelaxResult relax(Engine& e, double tol, long max_steps, const std::function<void()>& after_step, long check_every,
                  long min_steps) {
  RelaxResult r;
  for (r.steps = 0; r.steps < max_steps;) {
    e.step();
    ++r.steps;
    if (after_step) after_step();
    if (r.steps >= min_steps && r.steps % check_every == 0) {
      r.unbalanced = e.measure().unbalanced_force;
      if (r.unbalanced < tol) {
        r.converged = true;
        break;
      }
    }
  }
  if (!r.converged) r.unbalanced = e.measure().unbalanced_force;
  return r;
}

// ---------------------------------------------------------------------------------------------
// Guards.
void Oedometer::check_guards(bool full) {
  const ContactStats& s = engine.stats();
  const long step = engine.step_count();
  // Built only when a guard fires: this function runs after every step.
  auto where_text = [&] { return fmt::format("step {} ({} phase, x = {:.4g})", step, phase, growth.x()); };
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
  const double v_swell = phase == "swelling" && engine.dt() > 0 ? engine.plate().y * dr_over_r / engine.dt() : 0.0;
  // The fastest swelling so far: a packing thrown early still flies when a guard fires later.
  max_swelling_speed = std::max(max_swelling_speed, v_swell);
  auto swelling_too_fast = [&](double v_fast) { return v_fast < 10.0 * max_swelling_speed; };
  auto too_fast = [&] {
    return fmt::format(
        "Likely cause: swelling too fast for the load: x grows by {:.3g} per step now, and the growth alone moved "
        "the particles apart at up to {:.3g} m/s, which throws the packing (F = {} N); raise steps (rate driver) "
        "or use driver = \"quasi_static\".",
        growth.dx_per_step(), max_swelling_speed, scene.force);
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
  if (!std::isfinite(m.kinetic_energy) || m.kinetic_energy > energy_bound) {
    const auto [i, v_fast] = fastest();
    throw GuardStop(fmt::format(
        "{}: runaway kinetic energy {:.3g} J, more than the work all external loads can do over the box height "
        "({:.3g} J); fastest particle {} at {:.3g} m/s. {}",
        where_text(), m.kinetic_energy, energy_bound, i, v_fast, cause(v_fast, ": the integration is creating energy")));
  }
  // The packing is thrown apart: the plate rose more than twice as fast as swelling alone can
  // lift it (at constant packing fraction h/h0 = (1 + alpha_r x)^(2/3), eq. 1; an oedometer's
  // dilatancy is far smaller), so the curve would no longer be an oedometer curve.
  if (phase == "swelling" && engine.plate().active && h0 > 0) {
    const double dh = (engine.plate().y - h0) / h0, bound = 2.0 * std::pow(growth.swelling().volume_ratio(x_now), 2.0 / 3.0) - 1.0;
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

// ---------------------------------------------------------------------------------------------
// Cloud: radii uniform in [d_min, d_max]/2 and positions in a jittered lattice, from one seeded
// swelldem::Rng (std::mt19937_64, uniforms from its 53 high bits: the same numbers on every platform).
std::unique_ptr<Oedometer> build_oedometer(const Scene& s) {
  validate(s);
  Rng rng(s.seed);
  auto uniform = [&rng] { return rng.uniform(); };
  const double k_wall = s.k_wall > 0 ? s.k_wall : s.k0;
  const double cell = s.cloud_spacing * s.d_max;
  const long ncol = std::max(1L, static_cast<long>(s.width / cell));
  const double cw = s.width / static_cast<double>(ncol);
  Particles p;
  double top = 0;
  for (int i = 0; i < s.n_particles; ++i) {
    const double r = 0.5 * (s.d_min + (s.d_max - s.d_min) * uniform());
    const long col = i % ncol, row = i / ncol;
    const double x = static_cast<double>(col) * cw + r + (cw - 2 * r) * uniform();
    const double y = static_cast<double>(row) * cell + r + (cell - 2 * r) * uniform();
    p.add(x, y, r, s.rho, s.k0);
    top = std::max(top, y + r);
  }
  EngineParams q;
  q.law = contact_law_from_name(s.contact_law);
  q.mu = s.mu;
  q.mu_wall = s.mu_wall;
  q.nu = s.nu;
  q.gx = 0.0;
  q.gy = -s.gravity;
  q.restitution = s.restitution;
  q.local_damping = s.local_damping;
  q.dt_safety = s.dt_safety;
  q.dt_fixed = s.dt;
  q.dt_floor_overlap = s.dt_floor_overlap;
  q.skin = s.skin * s.d_max;
  q.walls = Walls{true, true, true, s.width, k_wall};
  Growth growth(SwellingLaw(s.alpha_r), SofteningLaw(s.k0, s.beta_k, s.gamma_k), p);
  auto o = std::unique_ptr<Oedometer>(new Oedometer{s, Engine(q, std::move(p)), std::move(growth)});
  double weight = 0;
  for (double m : o->engine.particles().m) weight += m * s.gravity;
  o->cloud_height = top;
  // No kinetic energy can come from anywhere but the loads' work over the box height (plus a
  // margin for the elastic energy released by softening, which is far smaller).
  o->energy_bound = (s.force + weight) * top * 2.0;
  Plate& plate = o->engine.plate();
  if (s.plate_mass > 0) {
    plate.mass = s.plate_mass;
  } else {  // one particle layer: width / d_mean spheres of diameter d_mean
    const double d_mean = 0.5 * (s.d_min + s.d_max);
    plate.mass = s.width / d_mean * sphere_mass(s.rho, 0.5 * d_mean);
  }
  return o;
}

long deposit(Oedometer& o, const std::function<void(double)>& progress) {
  o.phase = "deposition";
  o.engine.set_friction(o.scene.deposition_friction, o.scene.deposition_friction);
  long n = 0;
  const RelaxResult r = relax(
      o.engine, o.scene.deposition_tolerance, o.scene.settle_max_steps,
      [&] {
        ++n;
        o.check_guards(n % 100 == 0);
        if (progress && n % 2000 == 0) progress(0.0);
      },
      200);
  o.engine.set_friction(o.scene.mu, o.scene.mu_wall);
  if (!r.converged)
    throw GuardStop(fmt::format(
        "step {} (deposition phase): the packing did not settle within settle_max_steps = {} steps (unbalanced-force "
        "ratio {:.3g} > deposition_tolerance = {}). Likely cause: too little damping (restitution = {}, "
        "local_damping = {}) or too small a limit; raise settle_max_steps.",
        o.engine.step_count(), o.scene.settle_max_steps, r.unbalanced, o.scene.deposition_tolerance,
        o.scene.restitution, o.scene.local_damping));
  return r.steps;
}

long load_plate(Oedometer& o, const std::function<void(double)>& progress) {
  o.phase = "loading";
  Engine& e = o.engine;
  Plate& plate = e.plate();
  double top = 0;
  for (std::size_t i = 0; i < e.particles().size(); ++i) top = std::max(top, e.particles().y[i] + e.particles().r[i]);
  plate.active = true;
  plate.y = top;
  plate.v = 0;
  plate.load = 0;
  const long ramp = o.scene.load_steps;
  for (long s = 1; s <= ramp; ++s) {
    plate.load = o.scene.force * static_cast<double>(s) / static_cast<double>(ramp);
    e.step();
    o.check_guards(s % 100 == 0);
    if (progress && s % 2000 == 0) progress(0.0);
  }
  long n = 0;
  const RelaxResult r = relax(
      e, o.scene.settle_tolerance, o.scene.settle_max_steps,
      [&] {
        ++n;
        o.check_guards(n % 100 == 0);
        if (progress && n % 2000 == 0) progress(0.0);
      },
      100);
  if (!r.converged)
    throw GuardStop(fmt::format(
        "step {} (loading phase): no equilibrium under F = {} N within settle_max_steps = {} steps (unbalanced-force "
        "ratio {:.3g} > settle_tolerance = {}), so h0 is undefined. Likely cause: too little damping or too tight "
        "a tolerance; raise settle_max_steps or settle_tolerance.",
        e.step_count(), o.scene.force, o.scene.settle_max_steps, r.unbalanced, o.scene.settle_tolerance));
  o.h0 = plate.y;
  return ramp + r.steps;
}

double Oedometer::capped_increment(double x, double dx) const {
  const ContactStats& cs = engine.stats();
  const double mean_overlap = cs.sum_radius > 0 ? cs.sum_overlap / cs.sum_radius : 0.0;  // mean delta / mean r
  const SwellingLaw& swelling = growth.swelling();
  if (swelling.alpha_r > 0 && mean_overlap > 0)
    return std::min(dx, swelling.dx_for_dlnr(scene.qs_max_growth * mean_overlap, x));
  return dx;
}

// ---------------------------------------------------------------------------------------------
Recorder::Recorder(Oedometer& o, RunResult& result, const RunOptions& options, std::function<void(double)> progress)
    : o_(o), r_(result), options_(options), progress_(std::move(progress)),
      x_end_(o.scene.x_end_fraction * o.scene.x_max) {
  if (!options_.vtk_dir.empty() && options_.vtk_every > 0) std::filesystem::create_directories(options_.vtk_dir);
}

void Recorder::after_step(long swelling_step, double t, bool force) {
  const double x = o_.growth.x();
  const int n = o_.scene.curve_points;
  if (options_.vtk_every > 0 && swelling_step % options_.vtk_every == 0) snapshot(swelling_step);
  const bool due = next_ <= n && x >= x_end_ * static_cast<double>(next_) / static_cast<double>(n) * (1.0 - 1e-12);
  if (!due && !force) return;
  while (next_ <= n && x >= x_end_ * static_cast<double>(next_) / static_cast<double>(n) * (1.0 - 1e-12)) ++next_;
  const Measures m = o_.engine.measure();
  const double h = o_.engine.plate().y;
  r_.curve.push_back(CurvePoint{swelling_step, t, x, h, (h - o_.h0) / o_.h0, m.kinetic_energy, m.unbalanced_force,
                                m.max_overlap_ratio, m.coordination});
}

void Recorder::snapshot(long swelling_step) {
  if (options_.vtk_dir.empty() || swelling_step == last_vtk_) return;
  last_vtk_ = swelling_step;
  io::write_file_atomic(options_.vtk_dir / fmt::format("particles_{:09d}.vtk", swelling_step),
                        particles_vtk(o_.engine, fmt::format("swelldem x={:.6g} step={} plate_y={:.9g}", o_.growth.x(),
                                                             swelling_step, o_.engine.plate().y)));
}

namespace {

class RateDriver final : public SwellingDriver {
 public:
  std::string name() const override { return "rate"; }
  void run(Oedometer& o, Recorder& rec) override {
    const long steps = o.scene.steps;
    // eq. 3 with t = the step count: tau so that x(steps) = x_end_fraction * x_max.
    const double tau = static_cast<double>(steps) / std::log(1.0 / (1.0 - o.scene.x_end_fraction));
    const GrowthLaw law(o.scene.x_max, tau);
    const double t0 = o.engine.time();
    for (long s = 1; s <= steps; ++s) {
      o.engine.step();
      o.growth.apply(o.engine, law.x(static_cast<double>(s)));  // the growth hook, after each step
      o.check_guards(s % 100 == 0);
      rec.after_step(s, o.engine.time() - t0, s == steps);
      if (s % 1000 == 0) rec.progress(static_cast<double>(s) / static_cast<double>(steps));
    }
  }
};

class QuasiStaticDriver final : public SwellingDriver {
 public:
  std::string name() const override { return "quasi_static"; }
  // x in increments, each followed by a relaxation to qs_tolerance (and split so that the radius
  // growth of each part stays below qs_max_growth x the mean overlap). With qs_curve_tolerance = 0
  // the increments are x_end / curve_points; with qs_curve_tolerance > 0 they adapt: the
  // deviation of dh/h0 from the straight-line extrapolation of the last two points (~ curvature
  // dx^2) is kept near that value, so the steps are large where the curve is straight and small
  // near the peak, between dx0/16 and 4 dx0 (dx0 = x_end / curve_points).
  void run(Oedometer& o, Recorder& rec) override {
    const double x_end = rec.x_end(), dx0 = x_end / static_cast<double>(o.scene.curve_points);
    const double tol = o.scene.qs_curve_tolerance;
    const double t0 = o.engine.time();
    // The relaxations' damping is numerical (only the relaxed states are recorded); the
    // preparation keeps the scene's local_damping, so the packing is the same either way.
    const double scene_damping = o.engine.local_damping();
    if (o.scene.qs_local_damping >= 0) o.engine.set_local_damping(o.scene.qs_local_damping);
    long s = 0;
    double x = 0.0, dx = dx0;
    double xa = 0.0, ya = 0.0, xb = 0.0, yb = 0.0;  // the last two points (x, dh/h0)
    int points = 1;
    while (x < x_end * (1.0 - 1e-12)) {
      const double x_new = std::min(x_end, x + dx);
      // Sub-increments: the radius growth of each stays below qs_max_growth x the mean contact
      // overlap (dr/r = alpha_r dx / (3 (1 + alpha_r x)), eq. 1), each followed by a relaxation.
      for (double xs = x; xs < x_new;) {
        const double step = o.capped_increment(xs, x_new - xs);
        xs = (x_new - xs - step < 1e-12 * x_end) ? x_new : xs + step;
        o.growth.apply(o.engine, xs);
        long local = 0;
        const RelaxResult r = relax(o.engine, o.scene.qs_tolerance, o.scene.qs_max_steps, [&] {
          ++local;
          o.check_guards(local % 100 == 0);
        }, o.scene.qs_check_every);
        s += r.steps;
        if (!r.converged) rec.count_unconverged();
      }
      rec.after_step(s, o.engine.time() - t0, true);
      const double y = (o.engine.plate().y - o.h0) / o.h0;
      if (tol > 0.0 && points >= 2) {
        const double predicted = yb + (yb - ya) / (xb - xa) * (x_new - xb);
        const double err = std::abs(y - predicted);
        const double factor = err > 0.0 ? std::clamp(std::sqrt(tol / err), 0.5, 2.0) : 2.0;
        dx = std::clamp(dx * factor, dx0 / 16.0, 4.0 * dx0);
      }
      xa = xb;
      ya = yb;
      xb = x_new;
      yb = y;
      ++points;
      x = x_new;
      rec.progress(x / x_end);
    }
    o.engine.set_local_damping(scene_damping);
  }
};

}  // namespace

std::unique_ptr<SwellingDriver> make_driver(const Scene& s) {
  if (s.driver == "rate") return std::make_unique<RateDriver>();
  if (s.driver == "quasi_static") return std::make_unique<QuasiStaticDriver>();
  throw InputError(fmt::format("unknown driver '{}': known drivers are rate, quasi_static", s.driver));
}

std::string particles_vtk(const Engine& e, const std::string& title) {
  const Particles& p = e.particles();
  const std::size_t n = p.size();
  std::string s = fmt::format("# vtk DataFile Version 3.0\n{}\nASCII\nDATASET POLYDATA\nPOINTS {} double\n", title, n);
  for (std::size_t i = 0; i < n; ++i) s += fmt::format("{:.9g} {:.9g} 0\n", p.x[i], p.y[i]);
  s += fmt::format("VERTICES {} {}\n", n, 2 * n);
  for (std::size_t i = 0; i < n; ++i) s += fmt::format("1 {}\n", i);
  s += fmt::format("POINT_DATA {}\nSCALARS radius double 1\nLOOKUP_TABLE default\n", n);
  for (std::size_t i = 0; i < n; ++i) s += fmt::format("{:.9g}\n", p.r[i]);
  s += "SCALARS stiffness double 1\nLOOKUP_TABLE default\n";
  for (std::size_t i = 0; i < n; ++i) s += fmt::format("{:.9g}\n", p.k[i]);
  s += "SCALARS omega double 1\nLOOKUP_TABLE default\n";
  for (std::size_t i = 0; i < n; ++i) s += fmt::format("{:.9g}\n", p.omega[i]);
  s += "VECTORS velocity double\n";
  for (std::size_t i = 0; i < n; ++i) s += fmt::format("{:.9g} {:.9g} 0\n", p.vx[i], p.vy[i]);
  return s;
}

}  // namespace swelldem::dem
