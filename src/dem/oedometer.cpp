// The oedometer's engine parameters, its construction around a state, and the relaxation loop.
#include "swelldem/dem/oedometer.hpp"

#include <algorithm>
#include <cmath>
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

namespace {
// The plate's travel over the last check window against its largest excursion from where the
// relaxation began: a packing that still glides (a whole column pushing the plate at a steady speed
// with almost no net force on any body) keeps this ratio near (window / time it has glided).
class PlateTravel {
 public:
  PlateTravel(const Plate& plate, double floor) : start_(plate.y), last_check_(plate.y), excursion_(floor) {}
  void after_step(const Plate& plate) { excursion_ = std::max(excursion_, std::abs(plate.y - start_)); }
  // At a check: is the travel since the last check at most tolerance x the excursion so far (at
  // least the floor)?
  bool at_rest(const Plate& plate, double tolerance) {
    const double window = std::abs(plate.y - last_check_);
    last_check_ = plate.y;
    return window <= tolerance * excursion_;  // 0 <= 0 without a plate
  }

 private:
  double start_, last_check_, excursion_;
};
}  // namespace

RelaxResult relax(Engine& e, double tol, long max_steps, const std::function<void()>& after_step, long check_every,
                  long min_steps, PlateRest plate_rest) {
  RelaxResult r;
  PlateTravel travel(e.plate(), plate_rest.travel_floor);
  for (r.steps = 0; r.steps < max_steps;) {
    e.step();
    ++r.steps;
    if (after_step) after_step();
    travel.after_step(e.plate());
    if (r.steps % check_every != 0) continue;
    const bool plate_still = !plate_rest.bounded || travel.at_rest(e.plate(), tol);
    if (r.steps < min_steps) continue;
    r.unbalanced = e.measure().unbalanced_force;
    if (r.unbalanced < tol && plate_still) {
      r.converged = true;
      break;
    }
  }
  if (!r.converged) r.unbalanced = e.measure().unbalanced_force;
  return r;
}

}  // namespace swelldem::dem
