// dem/engine.hpp — the DEM engine: the step (velocity Verlet), the force loop and the time step.
//
// Where to look (a newcomer's map):
//   bodies ............... dem/bodies.hpp (particles as a structure of arrays, walls, plate)
//   contact laws ......... dem/contact_laws.hpp (the registry), dem/contact_hertz_mindlin.hpp,
//                          dem/contact_linear.hpp: each law's normal force; dem/contact.hpp: what a law is
//                          given and returns, and the interaction both laws inherit (DampedMindlin: damping,
//                          tangential spring, Coulomb cap, one inline interact() per dimension)
//   neighbour list ....... dem/neighbour_list.hpp (Verlet list from a cell list, its indexes by particle
//                          and by chunk, the particles near each wall, the pairs' tangential history)
//   force loop ........... src/dem/engine.cpp, Engine::forces_2d<Law, Friction>: pair_forces (pass 1, each
//                          pair's kinematics handed to Law::interact), then pair_sums and wall_forces
//                          (pass 2, each particle's sum, its walls and the plate through the same law)
//   integrator ........... src/dem/engine.cpp, Engine::step (velocity Verlet), Engine::kick<Dim, Gravity, LocalDamping, Rotation>
//   the 3D cell .......... src/dem/engine_3d.hpp: the 3D kick, drift and force loop (Engine::forces_3d:
//                          pair_forces_3d adds each pair to its particles, wall_forces_3d the cylinder,
//                          floor and plate; touching_pairs_avx512 the listing with AVX-512)
//   construction ......... src/dem/engine_setup.cpp (state, settings, time step, the measures)
//   measures ............. dem/measures.hpp (contact statistics, kinetic energy, unbalanced force, gaps)
//   growth / softening ... dem/growth.hpp (the hook the drivers call after each step)
//   preparation .......... dem/preparation.hpp (cloud, deposition, loading: a Packing)
//   drivers .............. dem/drivers.hpp (the registry), src/dem/driver_rate.cpp, src/dem/driver_quasi_static.cpp
//   guards ............... dem/guards.hpp (NaN, runaway energy, overlaps, the plate leaving the packing)
//
// Model: centres move in the (x, y) plane, rotation about z only, but the
// bodies are 3D spheres (bodies.hpp): particles, optional left/right/bottom
// rigid walls and a top plate that moves vertically under a prescribed load.
// The 3D cell (Particles::dimension = 3) is the same engine with its own
// instantiation of the hot loops (engine_3d.hpp): centres in (x, y, z), spin
// about any axis, the tangential history a vector turned with the contact
// frame, a vertical cylinder in place of the side walls; y is vertical in both.
// The dimension is a template parameter of the force loop, the kicks and the
// drift, chosen once with the loops (select_force_loop): no branch per pair.
// Contacts: the chosen law (normal force, the harmonic-mean contact stiffness,
// normal viscous damping set by a restitution coefficient, an incremental
// tangential spring k_t = kappa k_n with Coulomb cap; history per contact, kept
// across steps, stored as the force along the in-plane tangent, so it turns with
// the normal) and optional Cundall local damping. Neighbours: the Verlet list
// (neighbour_list.hpp), valid while every particle moved + grew less than skin/2
// (up to 8 particles, e.g. the two-particle column: every pair, no neighbour
// search at all).
// Time step: dt = dt_safety sqrt(m_min / k_n,max), re-estimated every step
// from the stiffest contact of the last force evaluation (floored), so it
// grows as particles soften and gain mass.
//
// The force loop is a template on the law and on the features a scene uses
// (friction, gravity, local damping): a frictionless scene has no tangential
// code in its force loop and no rotation in its kick. In 2D it runs in two
// passes: every pair of the list on its own (its kinematics and the law's
// interaction: no branch and no write to a particle, so the compiler vectorises
// it), then every particle sums the forces of its pairs in pair order and adds
// its walls. Both passes go chunk by chunk of 2048 particles (pass 1 on a
// chunk's pairs, then pass 2 on its particles, while the pair results are in
// cache). In 3D each block of pairs adds its touching pairs' results to their
// particles at once, in the same pair order (engine_3d.hpp). With several
// threads (EngineParams::threads) each takes whole chunks, the same particles
// in the 2D force loop, the kicks, the drift and the growth hook, so a
// particle's data stays on one core and a step hands work over a few times
// only (the 3D force loop shares its chunks by their work). Each particle's
// sum has one fixed order, and the contact statistics are summed over fixed
// blocks in block order: the thread count cannot change a bit. No globals; an
// Engine is used by one thread at a time (its own workers aside).
//
// state() takes the engine's state between two steps as a value (EngineState:
// what a stored packing holds); an Engine built from it continues the run:
// its first step rebuilds the neighbour list, carrying the tangential history
// over, and evaluates the forces afresh, as the first step of any engine does.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "swelldem/dem/bodies.hpp"
#include "swelldem/dem/contact_laws.hpp"
#include "swelldem/dem/measures.hpp"
#include "swelldem/dem/neighbour_list.hpp"
#include "swelldem/dem/worker_team.hpp"

namespace swelldem::dem {

// What a pair (i, j) of the 3D force loop puts on j when j belongs to another thread than i.
struct CrossPairForce {
  std::size_t j;
  Vec3 force, torque;
};

// An engine's state between two steps. Particles' fx, fy and torque are not part of it (the
// next force evaluation recomputes them).
struct EngineState {
  Particles particles;
  Plate plate;
  double time = 0.0;  // s
  long steps = 0;
  // Tangential spring history (force along the in-plane tangent, N) of the pairs that carry one,
  // sorted by (i, j), i < j. In 3D three values (x, y, z) per pair.
  std::vector<std::int32_t> pair_i, pair_j;
  std::vector<double> pair_ft;
  // left (3D: the cylinder), right, bottom, plate: one value per particle (3D: three, x y z)
  std::array<std::vector<double>, 4> wall_ft;
};

struct EngineParams {
  ContactLaw law = ContactLaw::hertz_mindlin;
  double mu = 0.8, mu_wall = 0.8;   // Coulomb friction
  double nu = 0.3;                  // kappa = 2(1-nu)/(2-nu)
  double gx = 0.0, gy = -9.81;      // m/s²
  double gz = 0.0;                  // m/s², 3D only (a tilted gravity in tests; the cell's is along -y)
  double restitution = 1.0;         // normal viscous damping (1 = none)
  double local_damping = 0.0;       // Cundall coefficient
  double dt_safety = 0.2;
  double dt_fixed = 0.0;            // s, > 0 overrides the criterion
  double dt_floor_overlap = 0.002;  // fraction of r_min, see Scene
  std::size_t all_pairs_max = 8;    // up to this many particles the list holds every pair (no neighbour
                                    // search); 0 = always search (the benchmark's general-kernel baseline)
  double skin = 0.0;                // m, Verlet skin; 0 => 0.15 * largest diameter
  Walls walls;
  // Threads for one engine's step (results do not depend on it): k >= 1 = k threads; 0 = automatic:
  // every core from kAutoThreadsMinParticles particles on (kAutoThreadsMinParticles3 in 3D), one
  // thread below (threads do not pay) and inside parallel runs (distribute/parallel.hpp: the cores
  // are busy with runs already).
  int threads = 0;
};

// From this many particles on a second thread pays (dem_bench threads, on a 2-core machine: 0.87x
// at 2 442 particles, 1.17x at 3 256, 1.30x at 4 070, 1.96x at 40 700; one chunk of 2048 particles
// or fewer leaves the second thread without work).
inline constexpr std::size_t kAutoThreadsMinParticles = 3000;
// The same for the 3D cell, whose one thread does more per particle-step in less time (dem_bench
// swell3d on stored packings, 2 cores: 0.93-1.04x at 4 000 grains, 1.27-1.36x at 8 000, 1.5-1.7x
// at 16 000).
inline constexpr std::size_t kAutoThreadsMinParticles3 = 6000;
// The threads an engine of n particles in `dimension` (2 or 3) uses for a requested count (0 =
// automatic, see EngineParams).
int engine_threads(int requested, std::size_t n, int dimension);

class Engine {
 public:
  Engine(const EngineParams& params, Particles particles);
  // Continues from a state (see above). Throws InputError when its arrays do not fit together.
  Engine(const EngineParams& params, EngineState state);
  EngineState state() const;

  // One velocity-Verlet step of size dt(): half kick, drift, neighbour check, forces, half kick; then dt is re-estimated.
  void step();

  // Call after changing r, m, inv_m, inv_I or k: updates the time-step floor and the skin budget
  // (radius growth counts against the Verlet skin). Finds the extremes below by a scan.
  void materials_changed();
  // The smallest mass and radius, the largest stiffness and radius of the particles.
  struct MaterialExtremes {
    double m_min, k_max, r_min, r_max;
  };
  // Those of p, by a scan (with no particle: infinite minima, zero maxima).
  static MaterialExtremes extremes_of(const Particles& p);
  // The same, for a caller that knows the extremes (the growth hook: its x = 0 extremes scaled);
  // they must be those of the particles' arrays, bit for bit.
  void materials_changed(const MaterialExtremes& extremes);
  // Calls update(i0, i1) on disjoint ranges covering the particles [0, size()), on the engine's
  // threads, and returns when all are done: for per-particle updates (the growth hook), which must
  // write particles of their own range only (then nothing depends on the thread count).
  template <class Update>
  void update_particles(const Update& update) {
    for_particles([&](int, std::size_t i0, std::size_t i1) { update(i0, i1); });
  }

  Particles& particles() { return p_; }
  const Particles& particles() const { return p_; }
  Plate& plate() { return plate_; }
  const Plate& plate() const { return plate_; }
  const EngineParams& params() const { return params_; }

  double time() const { return time_; }
  double dt() const { return dt_; }
  long step_count() const { return steps_; }
  long neighbour_builds() const { return list_.builds; }
  std::size_t pair_count() const { return list_.size(); }
  const ContactStats& stats() const { return stats_; }
  // The particles thread t of T works on in every loop of a step: whole chunks of the force loop,
  // those it owns there (thread_chunks in 2D, engine.cpp; the 3D loop's last split,
  // engine_3d.hpp), so that each particle's data stays with one thread's core; [first, last).
  std::pair<std::size_t, std::size_t> particle_range(int t, int T) const;

  Measures measure() const;
  // Elastic energy stored in the normal springs (verification of energy conservation).
  double normal_elastic_energy() const;
  // Index of the first particle with a non-finite state, or -1.
  long first_non_finite() const;
  // Fastest particle (for messages).
  long fastest_particle() const;

  // Changes the friction coefficients (e.g. a frictionless deposition); re-selects the force loop.
  void set_friction(double mu, double mu_wall);
  // Changes the Cundall local damping coefficient (in [0, 1)); re-selects the kick.
  void set_local_damping(double alpha);
  double local_damping() const { return params_.local_damping; }

  // Changes the gravity vector (m/s²; gz: 3D only); re-selects the kick.
  void set_gravity(double gx, double gy, double gz = 0.0);
  int dimension() const { return p_.dimension; }
  // The cell as a snapshot writer draws it (bodies.hpp): walls or cylinder, floor, plate.
  CellGeometry cell() const { return cell_geometry(p_.dimension, params_.walls, plate_); }
  // Changes the stiffness of the walls and the plate (same unit as the particles' k).
  void set_wall_stiffness(double k);

  // Evaluates the forces (and the contact statistics) now, if the last step did not: what the
  // first step of a new engine does before it moves anything.
  void evaluate_forces();
  // Forces the time-step estimate now (e.g. after materials changed a lot).
  void estimate_dt();
  // Fixes the time step at dt (s) from now on; 0 = re-estimated every step (the default).
  void set_dt_fixed(double dt);
  // Threads for the step from now on (EngineParams::threads: 0 = automatic); results do not change.
  void set_threads(int threads);
  int threads() const { return team_.size(); }

 private:
  // The hot loops, instantiated for the dimension and the features the scene uses (chosen once, at
  // construction and when a feature changes). The 3D parts are defined in engine_3d.hpp.
  template <class Law, bool Friction>
  void forces_2d();
  template <bool Friction>
  void pair_sums(std::size_t i0, std::size_t i1);
  template <class Law, bool Friction>
  void wall_forces(std::size_t i0, std::size_t i1, ContactStats& s, double& plate_force);
  template <class Law, bool Friction>
  void forces_3d();
  void split_force_loop_3d();
  template <class Law, bool Friction>
  void wall_forces_3d(std::size_t i0, std::size_t i1, ContactStats& s, double& plate_force);
  template <int Dim, bool Gravity, bool LocalDamping, bool Rotation, bool First>
  void kick(double h);
  template <bool LocalDamping, bool First>
  void kick_plate(double h);
  template <int Dim, bool Gravity, bool LocalDamping, bool Rotation>
  void kick_drift(double h);
  template <int Dim, bool Gravity, bool LocalDamping, bool Rotation>
  void pick_kicks();
  void drift(double h);
  void build_list_if_needed();
  using ForceLoop = void (Engine::*)();
  using KickLoop = void (Engine::*)(double);
  void select_force_loop();
  std::pair<std::size_t, std::size_t> thread_chunks(int t, int T) const;
  // Calls body(t, i0, i1) with each thread t's particle_range [i0, i1) on that thread; returns when
  // all are done. The body's results must not depend on the split (per-particle updates, maxima).
  template <class Body>
  void for_particles(const Body& body) {
    auto task = [&](int t, int T) {
      const auto range = particle_range(t, T);
      body(t, range.first, range.second);
    };
    team_.run(task);
  }
  void check_particles() const;

  EngineParams params_;
  Particles p_;
  Plate plate_;
  ForceLoop forces_ = nullptr;
  KickLoop kick_drift_ = nullptr, kick_second_ = nullptr;
  std::vector<double> dvx_, dvy_;  // a(t) dt/2 of the first half kick: the damping's velocity predictor
  std::vector<double> dvz_;        // 3D only
  std::vector<double> xyzr_;       // 3D with AVX-512: x, y, z, r of each particle side by side, copied per force evaluation
  double plate_dv_ = 0.0;
  double eta_ = 0.0;    // normal damping coefficient from the restitution
  double kappa_ = 0.0;  // k_t / k_n
  double time_ = 0.0, dt_ = 0.0;
  long steps_ = 0;
  double skin_ = 0.0;
  double m_min_ = 0.0, kn_floor_ = 0.0;
  bool forces_valid_ = false;
  bool sums_zeroed_ = false;  // the force and torque sums are zero (kick_drift did it for the force loop)
  ContactStats stats_;
  WorkerTeam team_;

  // The Verlet list, its indexes and the tangential history of its pairs.
  NeighbourList list_;
  // Pass 1's results in 2D, pair_count() values each (see engine.cpp).
  std::vector<double> pair_out_;
  // The 3D force loop's split among threads (engine_3d.hpp): each thread's chunks, the cross pairs
  // (pairs (i, j) whose j a later thread owns, in pair order) and their forces on j, one piece per
  // thread; for the list build and T they were made for; the contacts per chunk the split weighs.
  std::vector<std::size_t> force_chunks_;
  std::vector<std::int32_t> cross_pairs_;
  std::vector<std::vector<CrossPairForce>> cross_forces_;
  std::pair<long, int> force_split_key_{-1, 0};
  std::vector<double> chunk_contacts_;  // per chunk: touching pairs and wall contacts at the last evaluation
  std::vector<double> thread_work_, thread_seconds_;  // per thread: its share's work, and its time on it
  long split_evaluations_ = 0;                        // evaluations since the split was made
  bool split_weighed_contacts_ = false;               // it weighed contacts (known after one evaluation)
  // Statistics per fixed block of pairs and of particles (walls), and the plate's force per block of
  // particles: summed in block order, a fixed order whatever the threads.
  std::vector<ContactStats> pair_stats_, wall_stats_;
  std::vector<double> block_scratch_;  // per thread, a block of pairs' values for its statistics (2D)
  std::vector<std::size_t> waiting_blocks_;  // the particle blocks of the force loop's second round
  std::vector<double> block_plate_;
  // Tangential history of the wall contacts: left (3D: the cylinder), right, bottom, plate (3D:
  // three values per particle).
  std::array<std::vector<double>, 4> ftw_;
};

}  // namespace swelldem::dem
