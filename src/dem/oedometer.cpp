// The oedometer's engine parameters, its construction around a state, and the relaxation loop.
#include "swelldem/dem/oedometer.hpp"

#include <utility>

namespace swelldem::dem {

std::string_view to_string(Phase phase) {
  switch (phase) {
    case Phase::cloud: return "cloud";
    case Phase::deposition: return "deposition";
    case Phase::loading: return "loading";
    case Phase::swelling: return "swelling";
  }
  return "?";
}

EngineParams engine_params(const Scene& s) {
  EngineParams q;
  q.law = s.contact_law;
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
  const double k_wall = s.k_wall > 0 ? s.k_wall : s.k0;
  if (s.dimension == 3) q.walls = Walls{false, false, true, s.width, k_wall, true};  // the cylinder and the floor
  else q.walls = Walls{true, true, true, s.width, s.k_wall > 0 ? s.k_wall : s.k0};
  return q;
}

Oedometer make_oedometer(const Scene& s, EngineState state, double cloud_height) {
  Growth growth(SwellingLaw(s.alpha_r), SofteningLaw(s.k0, s.beta_k, s.gamma_k), state.particles);
  Oedometer o{s, Engine(engine_params(s), std::move(state)), std::move(growth)};
  double weight = 0;
  for (double m : o.engine.particles().m) weight += m * s.gravity * s.deposition_gravity;
  o.cloud_height = cloud_height;
  // No kinetic energy can come from anywhere but the loads' work over the box height (plus a
  // margin for the elastic energy released by softening, which is far smaller).
  o.energy_bound = (s.force + weight) * cloud_height * 2.0;
  return o;
}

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

}  // namespace swelldem::dem
