// dem/oedometer.hpp — one oedometer run in progress: engine, growth hook, scene, phase.
//
// The phases of a run (preparation.hpp: cloud, deposition, loading; then a
// swelling driver) all work on an Oedometer. It holds what they share and
// what the guards (guards.hpp) need to explain a stop: the phase, h0, the
// kinetic-energy bound and the fastest growth-driven speed seen so far.
// relax() is the relaxation loop every phase uses: steps until the
// unbalanced-force ratio falls below a tolerance and, for the quasi-static
// swelling, until the plate has stopped too (that ratio is small while a
// column glides at a steady speed).
#pragma once

#include <functional>
#include <string_view>

#include "swelldem/dem/engine.hpp"
#include "swelldem/dem/growth.hpp"
#include "swelldem/dem/scene.hpp"

namespace swelldem::dem {

enum class Phase { cloud, deposition, loading, swelling };
std::string_view to_string(Phase phase);

struct Oedometer {
  Scene scene;
  Engine engine;
  Growth growth;
  Phase phase = Phase::cloud;
  double cloud_height = 0;        // m, top of the initial cloud (the energy bound's height)
  double energy_bound = 0;        // J, runaway kinetic-energy guard
  double h0 = 0;                  // m, plate height at equilibrium under F at x = 0
  double max_swelling_speed = 0;  // m/s, largest growth-driven speed h (dr/r per step) / dt so far (guards)
};

// The engine's parameters for a scene (friction, damping, time step, walls with k_wall or k0).
EngineParams engine_params(const Scene& scene);
// An oedometer around a state of the scene's engine; sets the energy bound from cloud_height.
Oedometer make_oedometer(const Scene& scene, EngineState state, double cloud_height);

// Called now and then by long phases: the oedometer and the phase's fraction done (0 when unknown).
using Progress = std::function<void(const Oedometer&, double fraction)>;

struct RelaxResult {
  long steps = 0;
  bool converged = false;
  double unbalanced = 0;
};

// What a relaxation asks of the plate besides the unbalanced-force ratio. That ratio bounds
// accelerations only, and a tall column can glide (every grain pushing the plate up at a steady
// speed, the net forces near zero) long after it is met; `bounded` also waits for the plate to
// stop. Its travel is measured against its largest excursion since the relaxation began, or
// against travel_floor when that is larger (a part whose swelling and softening nearly cancel
// moves the plate little: its jitter would otherwise have to fall below a fraction of that).
struct PlateRest {
  bool bounded = false;
  double travel_floor = 0.0;  // m
};

// Steps until measure().unbalanced_force < tolerance (checked every `check_every` steps, at least
// min_steps), or max_steps. With plate_rest.bounded the plate's travel over the last `check_every`
// steps must also be at most tolerance x max(its largest excursion from where the relaxation
// began, plate_rest.travel_floor) (a scene without a plate has no travel). `after_step` runs
// after each step (guards).
RelaxResult relax(Engine& engine, double tolerance, long max_steps, const std::function<void()>& after_step = {},
                  long check_every = 100, long min_steps = 0, PlateRest plate_rest = {});

}  // namespace swelldem::dem
