// dem/simulation.hpp — DEM oedometer runs, from a scene or a prepared packing to a Δh/h0 curve.
//
// run_oedometer goes through the paper's procedure: prepare() (cloud,
// deposition under gravity, plate loaded with F, equilibrium h0), then
// swell(): swelling and softening driven by x (rate driver, eq. 3, or the
// quasi-static driver), Δh/h0 recorded. swell() starts from a Packing value
// (preparation.hpp), so one packing serves many swelling runs (an ensemble, a
// force sweep, a stored packing read back) and gives the same bits each
// time. A guard stop (NaN, runaway kinetic energy, overlap beyond the guard,
// plate leaving the packing) is not an exception: the result says
// complete = false with a message naming the step, the particle and the
// likely cause (and the guard and cause as values), and keeps the curve so far. Invalid scenes (F <= 0, ...)
// and packings that do not fit the scene throw InputError. No globals: runs on
// different threads are independent. Writing results is the report layer's
// (report/run_report.hpp).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "swelldem/dem/guards.hpp"
#include "swelldem/dem/oedometer.hpp"
#include "swelldem/dem/preparation.hpp"
#include "swelldem/dem/scene.hpp"

namespace swelldem::dem {

struct CurvePoint {
  long step;                 // swelling steps since the start of swelling (x = 0)
  double t;                  // s, simulated time since the start of swelling
  double x;                  // governing variable
  double h;                  // m, plate height (bottom wall at 0)
  double dh_h0;              // (h - h0) / h0
  double kinetic_energy;     // J
  double unbalanced_force;   // max(mean |net particle force| / mean contact force, |plate net| / F)
  double max_overlap_ratio;  // largest overlap / smaller radius
  double coordination;       // 2 * particle-particle contacts / particles
};

struct RunOptions {
  Progress progress;  // called now and then with the phase's fraction done (none: silent)
  // Particle snapshots: every `snapshot_every` swelling steps (0 = none), `snapshot` is called
  // with the engine, the swelling step and x (the command line writes VTK files with it).
  long snapshot_every = 0;
  std::function<void(const Engine&, long step, double x)> snapshot;
  // Threads of the swelling phase's engine (EngineParams::threads: 0 = automatic, one thread below
  // kAutoThreadsMinParticles particles, kAutoThreadsMinParticles3 in 3D). The curve does not depend
  // on it, bit for bit.
  int threads = 0;
};

struct RunResult {
  double h0 = 0;                      // m, plate height at equilibrium under F at x = 0
  std::vector<CurvePoint> curve;      // recorded points, x increasing
  bool complete = false;              // false if a guard stopped the run
  std::string stop_message;           // names step, particle, likely cause
  Guard stop_guard = Guard::none;     // the guard that stopped the run, and the cause it names
  Cause stop_cause = Cause::none;
  long steps = 0;                     // all time steps (deposition, loading, swelling)
  long swelling_steps = 0;
  long deposition_steps = 0, loading_steps = 0;
  bool packing_reloaded = false;      // swell(): the packing was loaded again under the scene's loading keys
  double wall_s = 0;
  double particle_steps_per_s = 0;
  double peak_dh_h0 = 0, peak_x = 0, final_dh_h0 = 0, final_x = 0;
  double plate_mass = 0;              // kg, as used
  double tau = 0;                     // eq. 3, in steps (rate driver)
  double dt_min = 0, dt_max = 0;      // s, over the swelling phase (mean between recorded points)
  long neighbour_builds = 0;          // during the swelling phase
  long unconverged_increments = 0;    // quasi-static driver: increments that hit qs_max_steps
};

// prepare(scene), then swell().
RunResult run_oedometer(const Scene& scene, const RunOptions& options);
// The swelling phase of `scene` on (a copy of) `packing`, made to fit the scene by packing_for()
// (loaded again when only loading keys differ; refused when deposition keys differ).
RunResult swell(const Packing& packing, const Scene& scene, const RunOptions& options);

}  // namespace swelldem::dem
