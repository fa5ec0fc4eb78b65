// The preparation of a packing: cloud, deposition, loading (see preparation.hpp).
#include "swelldem/dem/preparation.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "swelldem/dem/guards.hpp"
#include "swelldem/dem/particle_order.hpp"
#include "swelldem/material.hpp"
#include "swelldem/random.hpp"

namespace swelldem::dem {
namespace {

// Random non-overlapping cloud: radii uniform in [d_min, d_max]/2 and positions in a jittered
// lattice, from one seeded swelldem::Rng (std::mt19937_64, uniforms from its 53 high bits: the same
// numbers on every platform). Every particle at the deposition stiffness; returns the cloud's top.
double build_cloud(const Scene& s, EngineState& state) {
  Rng rng(s.seed);
  const double k_dep = deposition_stiffness(s);
  const double cell = s.cloud_spacing * s.d_max;
  const long ncol = std::max(1L, static_cast<long>(s.width / cell));
  const double cw = s.width / static_cast<double>(ncol);
  double top = 0;
  for (int i = 0; i < s.n_particles; ++i) {
    const double r = 0.5 * (s.d_min + (s.d_max - s.d_min) * rng.uniform());
    const long col = i % ncol, row = i / ncol;
    const double x = static_cast<double>(col) * cw + r + (cw - 2 * r) * rng.uniform();
    const double y = static_cast<double>(row) * cell + r + (cell - 2 * r) * rng.uniform();
    state.particles.add(x, y, r, s.rho, k_dep);
    top = std::max(top, y + r);
  }
  for (auto& h : state.wall_ft) h.assign(state.particles.size(), 0.0);
  return top;
}

// The same in the 3D cell: the lattice's horizontal layer is the square cells of side
// cloud_spacing d_max that lie wholly inside the cylinder (in x, then z order), the layers stacked
// along y; each sphere jittered inside its cell, so inside the cylinder and apart from the others.
double build_cloud_3d(const Scene& s, EngineState& state) {
  Rng rng(s.seed);
  const double k_dep = deposition_stiffness(s);
  const double cell = s.cloud_spacing * s.d_max, R = 0.5 * s.width;
  const long across = std::max(1L, static_cast<long>(s.width / cell));
  const double offset = R - 0.5 * cell * static_cast<double>(across);  // the lattice centred on the axis
  std::vector<std::pair<double, double>> sites;                        // lower corners (x, z) of a layer's cells
  for (long a = 0; a < across; ++a)
    for (long b = 0; b < across; ++b) {
      const double x0 = offset + cell * static_cast<double>(a), z0 = offset + cell * static_cast<double>(b);
      const double fx = std::max(std::abs(x0 - R), std::abs(x0 + cell - R)), fz = std::max(std::abs(z0 - R), std::abs(z0 + cell - R));
      if (fx * fx + fz * fz <= R * R) sites.emplace_back(x0, z0);  // the cell's farthest corner inside
    }
  if (sites.empty())
    throw InputError(fmt::format("invalid scene: width = {} m holds no lattice cell of cloud_spacing * d_max = {} m inside "
                                 "the cylinder; use a wider cylinder or smaller particles",
                                 s.width, cell));
  double top = 0;
  for (int i = 0; i < s.n_particles; ++i) {
    const double r = 0.5 * (s.d_min + (s.d_max - s.d_min) * rng.uniform());
    const auto [x0, z0] = sites[static_cast<std::size_t>(i) % sites.size()];
    const long row = static_cast<long>(static_cast<std::size_t>(i) / sites.size());
    const double x = x0 + r + (cell - 2 * r) * rng.uniform();
    const double y = static_cast<double>(row) * cell + r + (cell - 2 * r) * rng.uniform();
    const double z = z0 + r + (cell - 2 * r) * rng.uniform();
    state.particles.add(x, y, z, r, s.rho, k_dep);
    top = std::max(top, y + r);
  }
  for (auto& h : state.wall_ft) h.assign(3 * state.particles.size(), 0.0);
  return top;
}

// Relaxes under the guards to `tolerance` (checked every `check_every` steps), reporting progress.
RelaxResult settle(Oedometer& o, double tolerance, long check_every, const Progress& progress) {
  long n = 0;
  return relax(
      o.engine, tolerance, o.scene.settle_max_steps,
      [&] {
        ++n;
        check_guards(o, n % 100 == 0);
        if (progress && n % 2000 == 0) progress(o, 0.0);
      },
      check_every);
}

// Gravity deposition, frictionless unless deposition_friction > 0, every body at the deposition
// stiffness, until the unbalanced-force ratio is below deposition_tolerance. Returns steps.
long deposit(Oedometer& o, const Progress& progress) {
  o.phase = Phase::deposition;
  const double k_dep = deposition_stiffness(o.scene);
  o.engine.set_wall_stiffness(k_dep);
  o.engine.set_friction(o.scene.deposition_friction, o.scene.deposition_friction);
  o.engine.set_gravity(0.0, -o.scene.gravity * o.scene.deposition_gravity);
  const RelaxResult r = settle(o, o.scene.deposition_tolerance, 200, progress);
  if (!r.converged)
    throw GuardStop(Guard::not_settled, Cause::settling, fmt::format(
        "step {} (deposition phase): the packing did not settle within settle_max_steps = {} steps (unbalanced-force "
        "ratio {:.3g} > deposition_tolerance = {}). Likely cause: too little damping (restitution = {}, "
        "local_damping = {}) or too small a limit; raise settle_max_steps.",
        o.engine.step_count(), o.scene.settle_max_steps, r.unbalanced, o.scene.deposition_tolerance,
        o.scene.restitution, o.scene.local_damping));
  return r.steps;
}

// The stiffness of every particle and of the walls at fraction f of the loading ramp: geometric
// from the deposition stiffness to k0 (walls: k_wall or k0), exactly k0 at f = 1.
void ramp_stiffness(Oedometer& o, double f) {
  const Scene& s = o.scene;
  o.engine.set_gravity(0.0, -s.gravity * (f >= 1.0 ? 1.0 : std::pow(s.deposition_gravity, 1.0 - f)));
  const double k_dep = deposition_stiffness(s), k_wall = s.k_wall > 0 ? s.k_wall : s.k0;
  const double k = f >= 1.0 ? s.k0 : k_dep * std::pow(s.k0 / k_dep, f);
  const double kw = f >= 1.0 ? k_wall : k_dep * std::pow(k_wall / k_dep, f);
  auto& p = o.engine.particles();
  std::fill(p.k.begin(), p.k.end(), k);
  o.engine.set_wall_stiffness(kw);  // also tells the engine the particles changed
}

double plate_mass(const Scene& s) {
  if (s.plate_mass > 0) return s.plate_mass;
  const double d_mean = 0.5 * (s.d_min + s.d_max);  // one particle layer: width / d_mean spheres of d_mean
  if (s.dimension == 3) return layer_particles(s) * sphere_mass(s.rho, 0.5 * d_mean);  // (pi/4) (width / d_mean)²
  return s.width / d_mean * sphere_mass(s.rho, 0.5 * d_mean);
}

// Plate placed on the highest particle, F and the stiffness ramped over load_steps, then
// equilibrium to settle_tolerance: sets o.h0 (plate height). Returns steps.
long load_plate(Oedometer& o, const Progress& progress) {
  o.phase = Phase::loading;
  Engine& e = o.engine;
  Plate& plate = e.plate();
  double top = 0;
  for (std::size_t i = 0; i < e.particles().size(); ++i) top = std::max(top, e.particles().y[i] + e.particles().r[i]);
  plate = Plate{true, top, 0.0, plate_mass(o.scene), 0.0, 0.0};
  const long ramp = o.scene.load_steps;
  for (long s = 1; s <= ramp; ++s) {
    const double f = static_cast<double>(s) / static_cast<double>(ramp);
    plate.load = o.scene.force * f;
    ramp_stiffness(o, f);
    e.step();
    check_guards(o, s % 100 == 0);
    if (progress && s % 2000 == 0) progress(o, 0.0);
  }
  const RelaxResult r = settle(o, o.scene.settle_tolerance, 100, progress);
  if (!r.converged)
    throw GuardStop(Guard::not_settled, Cause::settling, fmt::format(
        "step {} (loading phase): no equilibrium under F = {} N within settle_max_steps = {} steps (unbalanced-force "
        "ratio {:.3g} > settle_tolerance = {}), so h0 is undefined. Likely cause: too little damping or too tight "
        "a tolerance; raise settle_max_steps or settle_tolerance.",
        e.step_count(), o.scene.force, o.scene.settle_max_steps, r.unbalanced, o.scene.settle_tolerance));
  o.h0 = plate.y;
  return ramp + r.steps;
}

// The loading phase from a packing's deposited state, under `scene`.
void load(Packing& p, const Scene& scene, const Progress& progress) {
  Oedometer o = make_oedometer(scene, p.deposited, p.cloud_height);
  p.loading_steps = load_plate(o, progress);
  p.h0 = o.h0;
  p.loaded = o.engine.state();
  p.scene = scene;
}

}  // namespace

Packing prepare(const Scene& scene_in, const Progress& progress) {
  validate(scene_in);
  Scene scene = scene_in;
  scene.deposition_stiffness = deposition_stiffness(scene_in);  // the value the deposit was made at, not "0 = k0"
  Packing p;
  p.scene = scene;
  EngineState cloud;
  p.cloud_height = scene.dimension == 3 ? build_cloud_3d(scene, cloud) : build_cloud(scene, cloud);
  Oedometer o = make_oedometer(scene, std::move(cloud), p.cloud_height);
  p.deposition_steps = deposit(o, progress);
  p.deposited = o.engine.state();
  // 3D: the deposit in height order, so that the threads' index runs are layers (particle_order.hpp).
  if (scene.dimension == 3) p.deposited = reordered(p.deposited, height_order(p.deposited.particles));
  load(p, scene, progress);  // from the deposited state, as reload() does: the same bits
  return p;
}

Packing packing_for(const Packing& stored, const Scene& scene_in, const Progress& progress) {
  // A scene that leaves the deposition stiffness to k0 takes the stiffness the packing was deposited at.
  Scene scene = scene_in;
  if (scene.deposition_stiffness == 0) scene.deposition_stiffness = deposition_stiffness(stored.scene);
  const std::vector<KeyDifference> diff = differing_keys(stored.scene, scene, KeyStage::deposition);
  if (!diff.empty()) {
    std::string keys;
    for (const auto& d : diff) keys += fmt::format("{}{} = {} in the packing, {} in the scene", keys.empty() ? "" : "; ", d.key, d.a, d.b);
    throw InputError(Location{stored.source, 0, 0, ""},
                     fmt::format("this packing was deposited for another scene ({}); prepare packings for this scene "
                                 "with `swelldem prepare`, or use the packing's values",
                                 keys));
  }
  validate(scene);
  Packing p = stored;
  if (!differing_keys(stored.scene, scene, KeyStage::loading).empty()) load(p, scene, progress);
  p.scene = scene;
  return p;
}

}  // namespace swelldem::dem
