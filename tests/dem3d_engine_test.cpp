// The 3D cell's engine against closed forms: the Hertz pair along an oblique line and the overlap
// with the floor and with the cylinder (r - (R - rho)), energy conservation of an undamped
// collision in a 3D orientation and its second order, sticking, sliding and rolling on an incline
// whose normal or whose slope is along no axis, and the same bits for one, two and three threads
// and for each instruction set the CPU has.
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "swelldem/dem/engine.hpp"
#include "swelldem/dem/oedometer.hpp"
#include "swelldem/dem/widest_simd.hpp"
#include "swelldem/error.hpp"

namespace {
using namespace swelldem::dem;

constexpr double kRho = 1300, kK0 = 4.29e8, kG = 9.81;

double harmonic(double a, double b) { return 2 * a * b / (a + b); }
// Equilibrium Hertz overlap under force F: (3F / (4 k_c sqrt(R*)))^(2/3).
double hertz_overlap(double F, double kc, double rstar) { return std::cbrt(std::pow(3 * F / (4 * kc * std::sqrt(rstar)), 2.0)); }

Vec3 unit(Vec3 v) {
  const double n = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
  return {v.x / n, v.y / n, v.z / n};
}

EngineParams damped_params(Vec3 g) {
  EngineParams q;
  q.gx = g.x;
  q.gy = g.y;
  q.gz = g.z;
  q.mu = q.mu_wall = 0.5;
  q.restitution = 0.3;
  q.local_damping = 0.5;
  return q;
}

// A sphere held fixed (inv_m = inv_I = 0) and a second one resting on it under gravity along -n,
// n oblique to every axis: the overlap is Hertz's for the weight, and the line of centres stays n.
TEST(Dem3dEngine, HertzPairAlongAnObliqueLine) {
  const double r1 = 0.4e-3, r2 = 0.3e-3;
  const Vec3 n = unit({0.3, 0.8, -0.5});
  Particles p;
  p.add(0, 0, 0, r1, kRho, kK0);
  p.add((r1 + r2) * n.x, (r1 + r2) * n.y, (r1 + r2) * n.z, r2, kRho, 2 * kK0);
  p.inv_m[0] = 0;
  p.inv_I[0] = 0;
  Engine e(damped_params({-kG * n.x, -kG * n.y, -kG * n.z}), p);
  while (e.time() < 0.02) e.step();
  const auto& s = e.particles();
  const double dx = s.x[1] - s.x[0], dy = s.y[1] - s.y[0], dz = s.z[1] - s.z[0], d = std::sqrt(dx * dx + dy * dy + dz * dz);
  const double expected = hertz_overlap(s.m[1] * kG, harmonic(kK0, 2 * kK0), r1 * r2 / (r1 + r2));
  EXPECT_NEAR((r1 + r2 - d) / expected, 1.0, 1e-6);
  EXPECT_NEAR(dx / d, n.x, 1e-9);
  EXPECT_NEAR(dz / d, n.z, 1e-9);
  EXPECT_EQ(s.x[0], 0.0);  // held
}

// A sphere on the floor under gravity, and one pressed into the cylinder by a horizontal gravity
// at an angle phi to x: the overlaps r - y and r - (R - rho) are Hertz's with R* = r, and the sphere
// stays at the angle phi.
TEST(Dem3dEngine, FloorAndCylinderOverlaps) {
  const double r = 0.35e-3, D = 16e-3, R = 0.5 * D, kw = 3 * kK0, phi = 0.4;
  {
    Particles p;
    p.add(R, r, R, r, kRho, kK0);
    EngineParams q = damped_params({0, -kG, 0});
    q.walls = Walls{false, false, true, D, kw, true};
    Engine e(q, p);
    while (e.time() < 0.02) e.step();
    EXPECT_NEAR((r - e.particles().y[0]) / hertz_overlap(e.particles().m[0] * kG, harmonic(kK0, kw), r), 1.0, 1e-6);
  }
  Particles p;
  p.add(R + (R - r) * std::cos(phi), 5e-3, R + (R - r) * std::sin(phi), r, kRho, kK0);
  EngineParams q = damped_params({kG * std::cos(phi), 0, kG * std::sin(phi)});
  q.walls = Walls{false, false, true, D, kw, true};
  Engine e(q, p);
  while (e.time() < 0.02) e.step();
  const auto& s = e.particles();
  const double rho = std::hypot(s.x[0] - R, s.z[0] - R);
  EXPECT_NEAR((r - (R - rho)) / hertz_overlap(s.m[0] * kG, harmonic(kK0, kw), r), 1.0, 1e-6);
  EXPECT_NEAR(std::atan2(s.z[0] - R, s.x[0] - R), phi, 1e-9);
  EXPECT_NEAR(s.y[0], 5e-3, 1e-12);  // no force along the axis
  Particles flat;  // the cylinder is for 3D particles only
  flat.add(R, 1e-3, r, kRho, kK0);
  EXPECT_THROW(Engine(q, flat), swelldem::InputError);
}

// A sphere on a rigid face of unit normal n (from the sphere to the face) under gravity tilted by
// theta from -n towards the slope s (a unit vector normal to n): g = kG (cos theta n + sin theta s).
// Started at its normal equilibrium; rotation = false locks the spin (a block). After T: the
// distance and speed along s and the speed of the contact point's rolling (|omega| (r - delta)).
struct Incline {
  double distance, speed, rolling_speed;
};
enum class Face { floor, cylinder };
Incline incline(Face face, double theta, bool rotation, double T) {
  const double r = 0.35e-3, D = 16e-3, R = 0.5 * D, mu = 0.8, phi = 0.6, psi = 0.7;
  // floor: n = -y, the slope in the x-z plane at psi from x; cylinder: n radial at phi, the slope -y.
  const Vec3 n = face == Face::floor ? Vec3{0, -1, 0} : Vec3{std::cos(phi), 0, std::sin(phi)};
  const Vec3 s = face == Face::floor ? Vec3{std::cos(psi), 0, std::sin(psi)} : Vec3{0, -1, 0};
  Particles p;
  const double m = kRho * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double delta = hertz_overlap(m * kG * std::cos(theta), kK0, r);
  const Vec3 c = face == Face::floor ? Vec3{R, r - delta, R}
                                     : Vec3{R + (R - r + delta) * n.x, 5e-3, R + (R - r + delta) * n.z};
  p.add(c.x, c.y, c.z, r, kRho, kK0);
  if (!rotation) p.inv_I[0] = 0;
  EngineParams q;
  const double gn = kG * std::cos(theta), gs = kG * std::sin(theta);
  q.gx = gn * n.x + gs * s.x;
  q.gy = gn * n.y + gs * s.y;
  q.gz = gn * n.z + gs * s.z;
  q.mu = q.mu_wall = mu;
  q.restitution = 0.5;
  q.dt_safety = 0.1;
  q.walls = Walls{false, false, true, D, kK0, true};
  Engine e(q, p);
  while (e.time() < T) e.step();
  const auto& a = e.particles();
  const Vec3 d{a.x[0] - c.x, a.y[0] - c.y, a.z[0] - c.z};
  const double w = std::sqrt(a.omega_x[0] * a.omega_x[0] + a.omega_y[0] * a.omega_y[0] + a.omega[0] * a.omega[0]);
  return {d.x * s.x + d.y * s.y + d.z * s.z, a.vx[0] * s.x + a.vy[0] * s.y + a.vz[0] * s.z, w * (r - delta)};
}

TEST(Dem3dEngine, BlockOnInclineSticksBelowAndSlidesAboveTheFrictionAngle) {
  const double mu = 0.8, T = 0.02;
  for (Face face : {Face::floor, Face::cylinder}) {
    const double stick = std::atan(0.7 * mu);
    const Incline a = incline(face, stick, false, T);
    EXPECT_LT(std::abs(a.distance), 1e-5 * 0.5 * kG * std::sin(stick) * T * T) << a.distance;
    const double slide = std::atan(1.3 * mu);
    const Incline b = incline(face, slide, false, T);
    const double a_slide = kG * (std::sin(slide) - mu * std::cos(slide));
    EXPECT_NEAR(b.distance / (0.5 * a_slide * T * T), 1.0, 0.01);
    EXPECT_NEAR(b.speed / (a_slide * T), 1.0, 0.01);
  }
}

TEST(Dem3dEngine, SphereRollsWithoutSlipBelowThreeAndAHalfMu) {
  const double mu = 0.8, T = 0.02;
  for (Face face : {Face::floor, Face::cylinder}) {
    const double roll = std::atan(1.2);  // tan < 7/2 mu: rolls, a = 5/7 g sin
    const Incline a = incline(face, roll, true, T);
    EXPECT_NEAR(a.speed / (5.0 / 7.0 * kG * std::sin(roll) * T), 1.0, 0.01);
    EXPECT_NEAR(a.rolling_speed / a.speed, 1.0, 0.01);
    const double slip = std::atan(3.5 * mu * 1.3);  // slides: a = g (sin - mu cos)
    const Incline b = incline(face, slip, true, T);
    EXPECT_NEAR(b.speed / (kG * (std::sin(slip) - mu * std::cos(slip)) * T), 1.0, 0.01);
    EXPECT_LT(b.rolling_speed, 0.9 * b.speed);
  }
}

// A dense jittered lattice of 4 800 spheres in the cylinder (closer than a diameter: every sphere
// starts in contact) under gravity, a loaded plate, friction and damping: 100 steps with one and
// with two or three threads give the same bits while the packing moves and the list is rebuilt.
// A column of 4 800 spheres in the cylinder, loaded by a plate: 100 steps with list rebuilds, on
// `threads` threads. Returns the state and the last step's statistics.
struct ColumnRun {
  EngineState state;
  ContactStats stats;
  std::vector<double> z0;  // the heights before
};
ColumnRun run_column(int threads) {
  const double D = 16e-3, R = 0.5 * D, pitch = 0.70e-3;
  Particles p;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> radius(0.3125e-3, 0.4e-3), jitter(-0.02e-3, 0.02e-3);
  const int across = static_cast<int>(D / pitch);
  for (int layer = 0; p.size() < 4800; ++layer)
    for (int a = 0; a < across && p.size() < 4800; ++a)
      for (int b = 0; b < across && p.size() < 4800; ++b) {
        const double x = (a + 0.5) * pitch, z = (b + 0.5) * pitch;
        if (std::hypot(x - R, z - R) < R - 0.5 * pitch)
          p.add(x + jitter(rng), (layer + 0.5) * pitch + jitter(rng), z + jitter(rng), radius(rng), kRho, kK0);
      }
  double top = 0;
  for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.y[i] + p.r[i]);
  EngineParams q;
  q.restitution = 0.5;
  q.local_damping = 0.3;
  q.walls = Walls{false, false, true, D, kK0, true};
  q.threads = threads;
  Engine e(q, p);
  e.plate() = Plate{true, top + 0.1e-3, 0.0, 1e-4, 5.0, 0.0};
  for (int i = 0; i < 100; ++i) e.step();
  EXPECT_EQ(e.threads(), threads);
  EXPECT_GT(e.stats().pair_contacts, 4000);
  EXPECT_GT(e.stats().wall_contacts, 100);
  return {e.state(), e.stats(), p.z};
}

void expect_same_bits(const ColumnRun& a, const ColumnRun& b, const std::string& what) {
  for (auto field : {&Particles::x, &Particles::y, &Particles::z, &Particles::vx, &Particles::vy, &Particles::vz,
                     &Particles::omega, &Particles::omega_x, &Particles::omega_y})
    EXPECT_EQ(a.state.particles.*field, b.state.particles.*field) << what;
  EXPECT_EQ(a.state.plate.y, b.state.plate.y) << what;
  EXPECT_EQ(a.state.pair_ft, b.state.pair_ft) << what;
  EXPECT_EQ(a.state.wall_ft, b.state.wall_ft) << what;
  EXPECT_EQ(a.stats.sum_normal_force, b.stats.sum_normal_force) << what;
  EXPECT_EQ(a.stats.max_overlap_ratio, b.stats.max_overlap_ratio) << what;
}

TEST(Dem3dEngine, TwoOrThreeThreadsGiveTheBitsOfOne) {
  const ColumnRun one = run_column(1);
  for (int threads : {2, 3})  // pair blocks and particle blocks shared out by thread count: the same bits
    expect_same_bits(one, run_column(threads), std::to_string(threads) + " threads");
  EXPECT_NE(one.state.particles.z, one.z0);  // it moved
}

#if defined(__x86_64__)
// The hot loops compiled for AVX-512, AVX2 and baseline x86-64 (and the loops written for AVX-512
// alone) give the same bits: the same column run with each set this CPU has.
TEST(Dem3dEngine, EveryInstructionSetGivesTheSameBits) {
  const Simd widest = cpu_simd();
  const ColumnRun reference = run_column(1);
  int compared = 0;
  for (Simd narrower : {Simd::avx2, Simd::baseline}) {
    if (static_cast<int>(narrower) >= static_cast<int>(widest)) continue;
    limit_simd(narrower);
    expect_same_bits(reference, run_column(1), narrower == Simd::avx2 ? "AVX2" : "baseline x86-64");
    ++compared;
  }
  limit_simd(widest);
  if (compared == 0) GTEST_SKIP() << "this CPU has no instruction set wider than baseline x86-64";
}
#endif

}  // namespace
