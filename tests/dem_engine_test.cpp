// The DEM engine against closed forms: static Hertz overlaps (two spheres pressed by F, a sphere
// on the bottom wall), energy conservation and its convergence order, the restitution set by the
// viscous damping, sticking and sliding on an incline (Coulomb), rolling without slip, and the
// Verlet list (results independent of the skin, bitwise), friction switched off mid-run, the
// local damping's (1 - alpha) g fall, set mid-run; a step split over threads gives the same bits.
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "swelldem/dem/preparation.hpp"
#include "swelldem/dem/engine.hpp"
#include "swelldem/error.hpp"
#include "swelldem/distribute/parallel.hpp"

namespace {
using namespace swelldem::dem;

constexpr double kRho = 1300, kK0 = 4.29e8;

double harmonic(double a, double b) { return 2 * a * b / (a + b); }
// Equilibrium Hertz overlap under force F: (3F / (4 k_c sqrt(R*)))^(2/3).
double hertz_overlap(double F, double kc, double rstar) { return std::cbrt(std::pow(3 * F / (4 * kc * std::sqrt(rstar)), 2.0)); }

EngineParams quiet_params() {
  EngineParams q;
  q.gx = 0;
  q.gy = 0;
  q.mu = 0.8;
  q.mu_wall = 0.8;
  q.restitution = 0.3;
  q.local_damping = 0.5;
  return q;
}

TEST(DemEngine, TwoSpheresPressedByAForce) {
  const double r1 = 0.35e-3, r2 = 0.3e-3, F = 0.2, kw = 2 * kK0;
  Particles p;
  p.add(1e-3, r1, r1, kRho, kK0);
  p.add(1e-3, 2 * r1 + r2, r2, kRho, 4 * kK0);  // unequal stiffness: harmonic mean 1.6 k0
  EngineParams q = quiet_params();
  q.walls.bottom = true;
  q.walls.k = kw;
  Engine e(q, p);
  e.plate() = Plate{true, 2 * r1 + 2 * r2, 0.0, 1e-6, F, 0.0};
  const RelaxResult r = relax(e, 1e-11, 3'000'000);
  ASSERT_TRUE(r.converged) << r.unbalanced;
  const auto& s = e.particles();
  const double pair = r1 + r2 - (s.y[1] - s.y[0]);
  EXPECT_NEAR(pair / hertz_overlap(F, harmonic(kK0, 4 * kK0), r1 * r2 / (r1 + r2)), 1.0, 1e-6);
  EXPECT_NEAR((r1 - s.y[0]) / hertz_overlap(F, harmonic(kK0, kw), r1), 1.0, 1e-6);  // bottom wall, R* = r1
  EXPECT_NEAR((r2 - (e.plate().y - s.y[1])) / hertz_overlap(F, harmonic(4 * kK0, kw), r2), 1.0, 1e-6);  // plate
  EXPECT_DOUBLE_EQ(s.x[0], 1e-3);  // purely vertical forces: no lateral drift
}

TEST(DemEngine, SphereRestingOnTheBottomWall) {
  const double r = 0.4e-3, g = 9.81;
  Particles p;
  p.add(2e-3, r, r, kRho, kK0);
  EngineParams q = quiet_params();
  q.gy = -g;
  q.walls.bottom = true;
  q.walls.k = kK0;
  Engine e(q, p);
  const RelaxResult res = relax(e, 1e-11, 3'000'000);
  ASSERT_TRUE(res.converged) << res.unbalanced;
  const double m = e.particles().m[0];
  EXPECT_NEAR(m, kRho * 4.0 / 3.0 * std::numbers::pi * r * r * r, 1e-18);
  EXPECT_NEAR((r - e.particles().y[0]) / hertz_overlap(m * g, kK0, r), 1.0, 1e-6);  // k_c = harmonic(k0, k0) = k0
}

// Head-on frictionless, undamped collision of two spheres along an oblique line n (unit; in the
// 2D layer n.z = 0, in the 3D cell a line out of every coordinate plane); energy error of velocity
// Verlet with a fixed step: max over the run of |E - E0| / E0, for dt, dt/2, dt/4.
struct Collision {
  ContactLaw law;
  double k;
  int dimension;
  Vec3 n;
};
double collision_energy_error(const Collision& c, double dt, double* v_after = nullptr) {
  const double r = 0.35e-3, v = 0.1, d = 2 * r + 1e-6;
  const Vec3 n = c.n;
  Particles p;
  if (c.dimension == 3) {
    p.add(0, 0, 0, r, kRho, c.k);
    p.add(n.x * d, n.y * d, n.z * d, r, kRho, c.k);
    p.vz = {n.z * v, -n.z * v};
  } else {
    p.add(0, 0, r, kRho, c.k);
    p.add(n.x * d, n.y * d, r, kRho, c.k);
  }
  p.vx = {n.x * v, -n.x * v};
  p.vy = {n.y * v, -n.y * v};
  EngineParams q;
  q.law = c.law;
  q.gx = q.gy = 0;
  q.mu = q.mu_wall = 0;
  q.restitution = 1;
  q.dt_fixed = dt;
  Engine e(q, p);
  const double e0 = e.measure().kinetic_energy;
  double worst = 0;
  for (int i = 0; i < 4'000'000 && e.time() < 2e-4; ++i) {
    e.step();
    worst = std::max(worst, std::abs(e.measure().kinetic_energy + e.normal_elastic_energy() - e0) / e0);
  }
  const Particles& s = e.particles();
  if (v_after) *v_after = s.vx[0] * n.x + s.vy[0] * n.y + (c.dimension == 3 ? s.vz[0] * n.z : 0.0);
  return worst;
}

TEST(DemEngine, UndampedCollisionConservesEnergyToSecondOrder) {
  // Unit lines: 0.6² + 0.8² = 1 and 0.48² + 0.6² + 0.64² = 1.
  for (const Collision& c : {Collision{ContactLaw::hertz_mindlin, kK0, 2, {0.6, 0.8, 0.0}},
                             Collision{ContactLaw::linear, 2e4, 2, {0.6, 0.8, 0.0}},
                             Collision{ContactLaw::hertz_mindlin, kK0, 3, {0.48, 0.6, 0.64}}}) {
    const std::string what = std::string(to_string(c.law)) + (c.dimension == 3 ? " 3D" : " 2D");
    const double dt = 4e-8;
    double v_after = 0;
    const double e1 = collision_energy_error(c, dt, &v_after);
    const double e2 = collision_energy_error(c, dt / 2);
    const double e3 = collision_energy_error(c, dt / 4);
    const double order1 = std::log2(e1 / e2), order2 = std::log2(e2 / e3);
    EXPECT_LT(e1, 1e-2) << what;
    EXPECT_NEAR(order1, 2.0, 0.25) << what << " errors " << e1 << " " << e2;
    EXPECT_NEAR(order2, 2.0, 0.25) << what << " errors " << e2 << " " << e3;
    EXPECT_NEAR(v_after, -0.1, 1e-3 * 0.1) << what;  // equal masses exchange velocities
  }
}

// Sphere thrown at the bottom wall (no gravity): rebound speed / impact speed.
double wall_restitution(ContactLaw law, double k, double e_set, double v0, double dt_safety = 0.05) {
  const double r = 0.3e-3;
  Particles p;
  p.add(1e-3, r + 1e-6, r, kRho, k);
  p.vy = {-v0};
  EngineParams q;
  q.law = law;
  q.gx = q.gy = 0;
  q.mu = q.mu_wall = 0;
  q.restitution = e_set;
  q.dt_safety = dt_safety;
  q.walls.bottom = true;
  q.walls.k = k;
  Engine e(q, p);
  for (int i = 0; i < 10'000'000 && !(e.particles().y[0] > r + 2e-6); ++i) e.step();
  return e.particles().vy[0] / v0;
}

// Two equal spheres colliding (m* = m/2): relative rebound speed / relative impact speed.
double pair_restitution(double e_set, double v0) {
  const double r = 0.35e-3;
  Particles p;
  p.add(0, 0, r, kRho, kK0);
  p.add(2 * r + 1e-6, 0, r, kRho, kK0);
  p.vx = {v0 / 2, -v0 / 2};
  EngineParams q;
  q.gx = q.gy = 0;
  q.mu = q.mu_wall = 0;
  q.restitution = e_set;
  q.dt_safety = 0.05;
  Engine e(q, p);
  for (int i = 0; i < 10'000'000 && !(e.particles().x[1] - e.particles().x[0] > 2 * r + 2e-6); ++i) e.step();
  return (e.particles().vx[1] - e.particles().vx[0]) / v0;
}

TEST(DemEngine, DampedCollisionHasTheSetRestitution) {
  for (double e_set : {0.2, 0.5, 0.8}) {
    for (double v0 : {0.01, 0.3}) {  // the calibration holds at any impact speed
      EXPECT_NEAR(wall_restitution(ContactLaw::hertz_mindlin, kK0, e_set, v0) / e_set, 1.0, 0.01) << e_set << " " << v0;
      // The linear dashpot force jumps from 0 at first contact, so its error is first order in dt
      // (Hertz damping grows like delta^(1/4) and has no jump): a finer step for the same 1 %.
      EXPECT_NEAR(wall_restitution(ContactLaw::linear, 2e4, e_set, v0, 0.005) / e_set, 1.0, 0.01) << e_set << " " << v0;
      EXPECT_NEAR(pair_restitution(e_set, v0) / e_set, 1.0, 0.01) << e_set << " " << v0;
    }
  }
}

struct InclineRun {
  double distance, speed, spin_speed;  // along the slope after T; spin_speed = -omega (r - delta)
};

// A sphere on the bottom wall with gravity tilted by theta (equivalent to an inclined wall),
// started at its normal equilibrium (no bounce); rotation = false locks the spin (a block).
Engine incline_engine(double theta, bool rotation) {
  const double r = 0.35e-3, g = 9.81, mu = 0.8;
  Particles p;
  p.add(5e-3, r, r, kRho, kK0);
  p.y[0] = r - hertz_overlap(p.m[0] * g * std::cos(theta), kK0, r);
  if (!rotation) p.inv_I[0] = 0;
  EngineParams q;
  q.gx = g * std::sin(theta);
  q.gy = -g * std::cos(theta);
  q.mu = q.mu_wall = mu;
  q.restitution = 0.5;
  q.dt_safety = 0.1;
  q.walls.bottom = true;
  q.walls.k = kK0;
  return Engine(q, p);
}

InclineRun incline(double theta, bool rotation, double T) {
  const double r = 0.35e-3;
  Engine e = incline_engine(theta, rotation);
  while (e.time() < T) e.step();
  const auto& s = e.particles();
  return {s.x[0] - 5e-3, s.vx[0], -s.omega[0] * (r - (r - s.y[0]))};
}

TEST(DemEngine, BlockOnInclineSticksBelowFrictionAngle) {
  const double mu = 0.8, T = 0.02, g = 9.81;
  const double stick = std::atan(0.7 * mu);
  const InclineRun a = incline(stick, false, T);
  const double free_slide = 0.5 * g * std::sin(stick) * T * T;  // ~1.1 mm if nothing held it
  EXPECT_LT(std::abs(a.distance), 1e-5 * free_slide) << a.distance;  // only the tangential spring deflection (~nm)
  const double slide = std::atan(1.3 * mu);
  const InclineRun b = incline(slide, false, T);
  const double a_slide = g * (std::sin(slide) - mu * std::cos(slide));
  EXPECT_NEAR(b.distance / (0.5 * a_slide * T * T), 1.0, 0.01);
  EXPECT_NEAR(b.speed / (a_slide * T), 1.0, 0.01);
}

TEST(DemEngine, SphereRollsWithoutSlipBelowThreeAndAHalfMu) {
  const double mu = 0.8, T = 0.02, g = 9.81;
  const double roll = std::atan(1.2);  // tan < 7/2 mu: rolls, a = 5/7 g sin
  const InclineRun a = incline(roll, true, T);
  EXPECT_NEAR(a.speed / (5.0 / 7.0 * g * std::sin(roll) * T), 1.0, 0.01);
  EXPECT_NEAR(a.spin_speed / a.speed, 1.0, 0.01);  // no slip at the contact
  const double slip = std::atan(3.5 * mu * 1.3);  // slides: a = g (sin - mu cos)
  const InclineRun b = incline(slip, true, T);
  EXPECT_NEAR(b.speed / (g * (std::sin(slip) - mu * std::cos(slip)) * T), 1.0, 0.01);
  EXPECT_LT(b.spin_speed, 0.9 * b.speed);  // slipping
}

// Friction switched off mid-run (the frictionless kernels: no tangential force, no rotation):
// the spin a rolling sphere had stays exactly as it was (no torque, none left over from the
// frictional phase) and the sphere now slides with a = g sin(theta).
TEST(DemEngine, FrictionSwitchedOffKeepsTheSpinAndSlides) {
  const double g = 9.81, theta = std::atan(1.2);
  Engine e = incline_engine(theta, true);
  while (e.time() < 0.01) e.step();
  const double spin = e.particles().omega[0];
  ASSERT_LT(spin, -1.0);  // rolling (clockwise for motion along +x)
  e.set_friction(0.0, 0.0);
  const double t0 = e.time(), v0 = e.particles().vx[0];
  while (e.time() < 0.02) e.step();
  EXPECT_EQ(e.particles().omega[0], spin);
  EXPECT_NEAR((e.particles().vx[0] - v0) / (g * std::sin(theta) * (e.time() - t0)), 1.0, 0.01);
}

// Cundall local damping on a falling sphere (no contact): F_y = -m g + alpha m g, so the sphere
// falls with (1 - alpha) g. Changed mid-run (set_local_damping, as the quasi-static driver does
// for its relaxations), the acceleration follows the new coefficient at once.
TEST(DemEngine, LocalDampingSetMidRunScalesTheFallAcceleration) {
  const double g = 9.81;
  Particles p;
  p.add(2e-3, 5e-3, 0.4e-3, kRho, kK0);
  EngineParams q = quiet_params();
  q.gy = -g;
  q.local_damping = 0.3;
  q.dt_fixed = 1e-6;
  Engine e(q, p);
  auto acceleration = [&] {  // over 1000 steps, once the sphere moves
    for (int i = 0; i < 10; ++i) e.step();
    const double v0 = e.particles().vy[0], t0 = e.time();
    for (int i = 0; i < 1000; ++i) e.step();
    return (e.particles().vy[0] - v0) / (e.time() - t0);
  };
  EXPECT_NEAR(acceleration() / (-(1 - 0.3) * g), 1.0, 1e-9);
  e.set_local_damping(0.6);
  EXPECT_EQ(e.local_damping(), 0.6);
  EXPECT_NEAR(acceleration() / (-(1 - 0.6) * g), 1.0, 1e-9);
  e.set_local_damping(0.0);  // the undamped kick
  EXPECT_NEAR(acceleration() / -g, 1.0, 1e-9);
  EXPECT_THROW(e.set_local_damping(1.0), swelldem::InputError);
}

// A deposited and loaded random packing: the Verlet list must never miss a contact, so the results
// are bitwise identical for a tiny and a large skin (pairs are visited in the same (i, j) order).
TEST(DemEngine, NeighbourListIndependentOfSkin) {
  auto run = [](double skin) {
    Scene s;
    s.n_particles = 60;
    s.skin = skin;
    const Packing p = prepare(s);
    Engine e(engine_params(s), p.loaded);
    for (int i = 0; i < 5000; ++i) e.step();
    auto y = p.loaded.particles.y;
    y.insert(y.end(), e.particles().y.begin(), e.particles().y.end());
    return std::pair{y, e.neighbour_builds()};
  };
  const auto [a, builds_a] = run(0.01);
  const auto [b, builds_b] = run(0.5);
  EXPECT_EQ(a, b);
  EXPECT_GT(builds_a, builds_b);
}

// The Verlet list notes the particles near the plate when it is built. A plate lowered by its
// caller after that (a driver placing it, a test) must touch at once: a row of spheres at rest,
// the plate far above them for the first step, then lowered onto them by delta; the next step's
// plate force is twenty Hertz contacts of overlap delta, in 2D and in 3D.
TEST(DemEngine, PlateLoweredAfterTheListsBuildTouchesAtOnce) {
  const double r = 0.3e-3, delta = 2e-6;
  for (const int dimension : {2, 3}) {
    Particles p;
    for (int i = 0; i < 20; ++i)
      dimension == 2 ? p.add((i + 0.5) * 1e-3, r, r, kRho, kK0) : p.add((i + 0.5) * 1e-3, r, 0.5e-3, r, kRho, kK0);
    EngineParams q;
    q.gx = q.gy = 0;
    q.restitution = 1.0;  // no damping: the force is Hertz's alone
    Engine e(q, p);
    e.plate() = Plate{true, 10 * r, 0.0, 1e-4, 0.0, 0.0};
    e.step();
    EXPECT_EQ(e.plate().contact_force, 0.0);
    e.plate().y = 2 * r - delta;
    e.step();
    const double F = e.plate().contact_force / 20;
    EXPECT_GT(F, 0.0) << dimension << "D";
    EXPECT_NEAR(hertz_overlap(F, kK0, r) / delta, 1.0, 1e-9) << dimension << "D";
  }
}

// A big layer (4 800 spheres, jittered lattice closer than a diameter: every sphere starts in
// contact) under gravity, walls and a loaded plate, friction and damping: 300 steps with one and
// with two threads give the same bits (fixed partition of the pairs and particles, every sum in
// one fixed order), while the layer moves and the neighbour list is rebuilt.
TEST(DemEngine, TwoThreadsGiveTheBitsOfOne) {
  const int cols = 80, rows = 60;
  const double pitch = 0.70e-3, width = cols * pitch;
  Particles p;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> radius(0.3125e-3, 0.4e-3), jitter(-0.02e-3, 0.02e-3);
  for (int row = 0; row < rows; ++row)
    for (int col = 0; col < cols; ++col)
      p.add((col + 0.5) * pitch + jitter(rng), (row + 0.5) * pitch + jitter(rng), radius(rng), kRho, kK0);
  EngineParams q;  // gravity, friction, restitution from the defaults
  q.restitution = 0.5;
  q.local_damping = 0.3;
  q.walls = Walls{true, true, true, width, kK0};
  auto run = [&](int threads) {
    q.threads = threads;
    Engine e(q, p);
    e.plate() = Plate{true, rows * pitch + 0.3e-3, 0.0, 1e-4, 5.0, 0.0};
    for (int i = 0; i < 300; ++i) e.step();
    EXPECT_EQ(e.threads(), threads);
    EXPECT_GT(e.stats().pair_contacts, 3000);  // a dense layer, not a gas
    EXPECT_GT(e.neighbour_builds(), 1);
    return std::pair{e.state(), e.stats()};
  };
  const auto [one, s1] = run(1);
  const auto [two, s2] = run(2);
  for (auto field : {&Particles::x, &Particles::y, &Particles::vx, &Particles::vy, &Particles::omega})
    EXPECT_EQ(one.particles.*field, two.particles.*field);
  EXPECT_EQ(one.plate.y, two.plate.y);
  EXPECT_EQ(one.pair_ft, two.pair_ft);
  EXPECT_EQ(s1.sum_normal_force, s2.sum_normal_force);
  EXPECT_EQ(s1.max_overlap_particle, s2.max_overlap_particle);
  EXPECT_NE(one.particles.y, p.y);  // it moved
}

// Automatic threads: one thread below the break-even particle count, the machine's cores above.
TEST(DemEngine, AutomaticThreadsOnlyForBigLayers) {
  EXPECT_EQ(engine_threads(0, kAutoThreadsMinParticles - 1, 2), 1);
  EXPECT_EQ(engine_threads(0, kAutoThreadsMinParticles, 2), swelldem::default_threads());
  EXPECT_EQ(engine_threads(0, kAutoThreadsMinParticles3 - 1, 3), 1);  // the 3D cell's own break-even
  EXPECT_EQ(engine_threads(0, kAutoThreadsMinParticles3, 3), swelldem::default_threads());
  EXPECT_EQ(engine_threads(3, 10, 2), 3);
  EXPECT_THROW(engine_threads(-1, 10, 2), swelldem::InputError);
  // Inside runs spread over several threads (sweeps, ensembles) the cores are busy: one thread.
  std::vector<int> inside(2, 0);
  swelldem::parallel_for(2, 2, [&](std::size_t i) { inside[i] = engine_threads(0, kAutoThreadsMinParticles, 2); });
  EXPECT_EQ(inside, (std::vector<int>{1, 1}));
  swelldem::parallel_for(1, 1, [&](std::size_t i) { inside[i] = engine_threads(0, kAutoThreadsMinParticles, 2); });
  EXPECT_EQ(inside[0], swelldem::default_threads());
}

}  // namespace
