// dem/simulation.hpp — one DEM oedometer run, from a scene to a Δh/h0 curve (the API of notes/DEM_API.md).
//
// run_oedometer goes through the paper's procedure: random non-overlapping
// cloud -> deposition under gravity -> plate placed and loaded with F ->
// equilibrium (h0) -> swelling and softening driven by x (rate driver, eq. 3,
// or quasi-static driver) -> Δh/h0 recorded. A guard stop (NaN, runaway
// kinetic energy, overlap beyond the guard, plate leaving the packing) is not
// an exception: the result says complete = false with a message naming the
// step, the particle and the likely cause, and keeps the curve so far.
// Invalid scenes (F <= 0, ...) throw InputError. No globals: runs on
// different threads are independent.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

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
  bool quiet = true;                  // progress bar on a terminal when false
  int vtk_every = 0;                  // swelling steps between VTK snapshots; 0 = none
  std::filesystem::path vtk_dir;      // where snapshots go (created)
  int threads = 1;                    // the engine is single-threaded; results are identical for any value
};

struct RunResult {
  double h0 = 0;                      // m, plate height at equilibrium under F at x = 0
  std::vector<CurvePoint> curve;      // recorded points, x increasing
  bool complete = false;              // false if a guard stopped the run
  std::string stop_message;           // names step, particle, likely cause
  long steps = 0;                     // all time steps (deposition, loading, swelling)
  long swelling_steps = 0;
  long deposition_steps = 0, loading_steps = 0;
  double wall_s = 0;
  double particle_steps_per_s = 0;
  double peak_dh_h0 = 0, peak_x = 0, final_dh_h0 = 0, final_x = 0;
  double plate_mass = 0;              // kg, as used
  double tau = 0;                     // eq. 3, in steps (rate driver)
  double dt_min = 0, dt_max = 0;      // s, over the swelling phase
  long neighbour_builds = 0;
  long unconverged_increments = 0;    // quasi-static driver: increments that hit qs_max_steps
};

RunResult run_oedometer(const Scene& scene, const RunOptions& options);
// Header: step,t,x,h,dh_h0,kinetic_energy,unbalanced_force,max_overlap_ratio,coordination (full precision).
std::string curve_csv(const RunResult& r);
nlohmann::json summary_json(const Scene& scene, const RunResult& r);
void plot_curve(const std::filesystem::path& png, const RunResult& r);

}  // namespace swelldem::dem
