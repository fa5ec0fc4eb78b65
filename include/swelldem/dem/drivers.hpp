// dem/drivers.hpp — the phases of an oedometer run and the swelling drivers.
//
// An Oedometer bundles the engine, the growth hook and the scene, and knows
// how to check the stability guards (throwing GuardStop, which run_oedometer
// turns into complete = false). The phases are free functions (build,
// deposit, load); the swelling is a SwellingDriver chosen by the scene:
//  * RateDriver ("rate"): the paper's procedure, x = x_max (1 - e^(-s/tau))
//    (eq. 3) with s the step count, growth applied after every step;
//  * QuasiStaticDriver ("quasi_static"): x in increments, each followed by a
//    relaxation until the unbalanced-force ratio is below qs_tolerance, read every
//    qs_check_every steps (default 100). That ratio measures acceleration, not speed:
//    it can be low while the packing still glides, so how often it is read matters
//    (bench/README.md section 1c: reading it every 10 steps ends relaxations early
//    and biases the curve; the default keeps the 100-step floor on purpose).
// Both record through the same Recorder, on the same x grid.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "swelldem/dem/engine.hpp"
#include "swelldem/dem/growth.hpp"
#include "swelldem/dem/scene.hpp"
#include "swelldem/dem/simulation.hpp"
#include "swelldem/error.hpp"

namespace swelldem::dem {

// A stability guard fired; what() names the step, the particle and the likely cause.
class GuardStop : public NumericalError {
 public:
  using NumericalError::NumericalError;
};

struct RelaxResult {
  long steps = 0;
  bool converged = false;
  double unbalanced = 0;
};

// Steps until measure().unbalanced_force < tolerance (checked every `check_every` steps, at least
// min_steps), or max_steps. `after_step` runs after each step (guards).
RelaxResult relax(Engine& engine, double tolerance, long max_steps, const std::function<void()>& after_step = {},
                  long check_every = 100, long min_steps = 0);

struct Oedometer {
  Scene scene;
  Engine engine;
  Growth growth;
  std::string phase = "cloud";
  double energy_bound = 0;   // J, runaway kinetic-energy guard
  double cloud_height = 0;   // m
  double h0 = 0;
  double max_swelling_speed = 0;  // m/s, largest growth-driven speed h (dr/r per step) / dt so far (guards' diagnosis)

  // The guards. full = also NaN/inf, kinetic energy, the packing thrown apart and the plate
  // position (O(N)); the overlap guard is O(1) (the force loop tracks the largest overlap) and
  // always checked.
  void check_guards(bool full);

  // The quasi-static driver's growth cap: the part of an x increment dx from x whose radius growth
  // (eq. 1) stays below qs_max_growth x the current mean contact overlap (all of dx when nothing
  // swells or nothing touches).
  double capped_increment(double x, double dx) const;
};

// Random non-overlapping cloud (seeded std::mt19937_64, a jittered lattice) in the box.
std::unique_ptr<Oedometer> build_oedometer(const Scene& scene);
// Gravity deposition until the unbalanced-force ratio is below deposition_tolerance. Returns steps.
long deposit(Oedometer& o, const std::function<void(double)>& progress = {});
// Plate placed on the highest particle, F ramped over load_steps, then equilibrium to
// settle_tolerance: sets o.h0 (plate height). Returns steps.
long load_plate(Oedometer& o, const std::function<void(double)>& progress = {});

class Recorder;

class SwellingDriver {
 public:
  virtual ~SwellingDriver() = default;
  virtual std::string name() const = 0;
  // Drives x from 0 to x_end = x_end_fraction * x_max, recording curve points.
  virtual void run(Oedometer& o, Recorder& rec) = 0;
};
std::unique_ptr<SwellingDriver> make_driver(const Scene& scene);

// Records curve points on the uniform x grid, writes VTK snapshots, shows progress.
class Recorder {
 public:
  Recorder(Oedometer& o, RunResult& result, const RunOptions& options, std::function<void(double)> progress);
  double x_end() const { return x_end_; }
  // Called after every swelling step; records when x passed the next grid point (or force = true).
  void after_step(long swelling_step, double t, bool force = false);
  void snapshot(long swelling_step);  // VTK
  void progress(double fraction) {
    if (progress_) progress_(fraction);
  }
  void count_unconverged() { ++r_.unconverged_increments; }

 private:
  Oedometer& o_;
  RunResult& r_;
  const RunOptions& options_;
  std::function<void(double)> progress_;
  double x_end_;
  int next_ = 1;
  long last_vtk_ = -1;
};

// Legacy VTK (POLYDATA, ASCII) of the particles: points, radius, velocity, spin; ParaView opens it.
std::string particles_vtk(const Engine& engine, const std::string& title);

}  // namespace swelldem::dem
