// dem/growth.hpp — the swelling and softening step: x -> radius, mass, inertia, stiffness of every particle.
//
// The hook the drivers call after each step (rate driver) or each increment
// (quasi-static driver). It applies eq. 1 (r = r0 (1 + alpha_r x)^(1/3)),
// constant density (m = m0 (1 + alpha_r x), I = 2/5 m r²) and eq. 2
// (k = k0 [beta_k + (1 - beta_k) e^(-gamma_k x)]) to every particle, from the
// values each had at x = 0, then tells the engine (time-step floor, Verlet
// skin budget), handing it the extremes it knows from x = 0. The walls keep
// their stiffness. An unchanged x costs nothing.
#pragma once

#include <vector>

#include "swelldem/dem/engine.hpp"
#include "swelldem/material.hpp"

namespace swelldem::dem {

class Growth {
 public:
  // Records every particle's radius, mass, inertia and stiffness as its x = 0 state.
  Growth(const SwellingLaw& swelling, const SofteningLaw& softening, const Particles& at_x0);

  // Sets every particle to its state at x (eqs. 1, 2), then engine.materials_changed().
  // Does nothing when x is the current x.
  void apply(Engine& engine, double x);
  // The same update at the current x, done even if nothing changed (what apply skips).
  void update(Engine& engine);
  double x() const { return x_; }
  // dx per engine step over the last change of x (rate driver: per step; quasi-static driver: an
  // increment over the relaxation steps before it), for the guards' diagnosis. 0 before any change.
  double dx_per_step() const { return dx_per_step_; }
  // k(x)/k0 of eq. 2 and r(x)/r0 of eq. 1 at the current x.
  double stiffness_ratio() const { return softening_.ratio(x_); }
  double radius_ratio() const { return swelling_.radius(1.0, x_); }
  const SwellingLaw& swelling() const { return swelling_; }  // eq. 1 as this scene set it up

 private:
  SwellingLaw swelling_;
  SofteningLaw softening_;
  std::vector<double> r0_, m0_, inv_m0_, inv_I0_, k0_;
  Engine::MaterialExtremes extremes0_;  // of m0_, k0_ and r0_
  double x_ = 0.0;
  double dx_per_step_ = 0.0;
  long last_step_ = 0;
};

}  // namespace swelldem::dem
