// The growth hook: eqs. 1 and 2 applied to every particle, constant density, walls untouched; the
// update inside a step the same bits as after it.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "swelldem/dem/growth.hpp"
#include "swelldem/error.hpp"

namespace {
using namespace swelldem;
using namespace swelldem::dem;

TEST(DemGrowth, RadiusMassInertiaStiffnessFollowEqs1And2) {
  Particles p;
  p.add(1e-3, 1e-3, 0.3e-3, 1300, 4.29e8);
  p.add(3e-3, 1e-3, 0.4e-3, 1300, 4.29e8);
  EngineParams q;
  q.walls.bottom = true;
  q.walls.k = 4.29e8;
  Engine e(q, p);
  const SwellingLaw sw(1.0);
  const SofteningLaw so(4.29e8, 0.01, 12);
  Growth g(sw, so, e.particles());
  for (double x : {0.1, 0.5, 0.25}) {
    g.apply(e, x);
    for (std::size_t i = 0; i < 2; ++i) {
      const double r0 = p.r[i], r = r0 * std::cbrt(1 + x);  // eq. 1
      const double m = 1300 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
      EXPECT_NEAR(e.particles().r[i], r, 1e-15 * r);
      EXPECT_NEAR(e.particles().m[i], m, 1e-13 * m);
      EXPECT_NEAR(e.particles().inv_m[i], 1 / m, 1e-13 / m);
      EXPECT_NEAR(e.particles().inv_I[i], 1 / (0.4 * m * r * r), 1e-12 / (0.4 * m * r * r));
      const double k = 4.29e8 * (0.01 + 0.99 * std::exp(-12 * x));  // eq. 2
      EXPECT_NEAR(e.particles().k[i], k, 1e-13 * k);
    }
  }
  EXPECT_EQ(e.params().walls.k, 4.29e8);  // walls do not soften
  EXPECT_THROW(g.apply(e, -0.1), InputError);
}

// A jittered lattice of spheres, closer than a diameter (all in contact from the start), under
// gravity with friction, damping and a loaded plate: in 3D 1 500 in a 16 mm cylinder, in 2D 1 200
// between walls 16 mm apart (several blocks of particles per thread).
Engine lattice(int dimension, int threads) {
  const double D = 16e-3, R = 0.5 * D, pitch = 0.70e-3;
  const std::size_t n = dimension == 3 ? 1500 : 1200;
  Particles p;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> radius(0.3125e-3, 0.4e-3), jitter(-0.02e-3, 0.02e-3);
  const int across = static_cast<int>(D / pitch);
  for (int layer = 0; p.size() < n; ++layer)
    for (int a = 0; a < across && p.size() < n; ++a) {
      const double x = (a + 0.5) * pitch, y = (layer + 0.5) * pitch;
      if (dimension == 2) {
        p.add(x + jitter(rng), y + jitter(rng), radius(rng), 1300, 4.29e8);
        continue;
      }
      for (int b = 0; b < across && p.size() < n; ++b) {
        const double z = (b + 0.5) * pitch;
        if (std::hypot(x - R, z - R) < R - 0.5 * pitch)
          p.add(x + jitter(rng), y + jitter(rng), z + jitter(rng), radius(rng), 1300, 4.29e8);
      }
    }
  double top = 0;
  for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.y[i] + p.r[i]);
  EngineParams q;
  q.restitution = 0.5;
  q.local_damping = 0.3;
  q.walls = dimension == 3 ? Walls{false, false, true, D, 4.29e8, true} : Walls{true, true, true, D, 4.29e8, false};
  q.threads = threads;
  Engine e(q, p);
  e.plate() = Plate{true, top + 0.1e-3, 0.0, 1e-4, 5.0, 0.0};
  return e;
}

// Growth::step (the update in the second half kick's pass) against Engine::step then
// Growth::apply: the same positions, velocities, materials, time steps and list builds, in 2D and
// 3D, on one and two threads, while x grows enough to rebuild the list by the radii alone.
TEST(DemGrowth, TheUpdateInsideTheStepGivesTheBitsOfTheUpdateAfterIt) {
  const SwellingLaw sw(1.0);
  const SofteningLaw so(4.29e8, 0.01, 12);
  for (int dimension : {2, 3})
    for (int threads : {1, 2}) {
      const std::string what = std::to_string(dimension) + "D, " + std::to_string(threads) + " thread(s)";
      Engine after = lattice(dimension, threads), inside = lattice(dimension, threads);
      Growth g_after(sw, so, after.particles()), g_inside(sw, so, inside.particles());
      for (int k = 1; k <= 300; ++k) {
        const double x = k < 200 ? 0.003 * k : 0.6;  // then x held: the steps without an update
        after.step();
        g_after.apply(after, x);
        g_inside.step(inside, x);
        ASSERT_EQ(after.dt(), inside.dt()) << what << ", step " << k;
      }
      const Particles &a = after.particles(), &b = inside.particles();
      for (auto field : {&Particles::x, &Particles::y, &Particles::z, &Particles::vx, &Particles::vy, &Particles::vz,
                         &Particles::omega, &Particles::r, &Particles::m, &Particles::inv_m, &Particles::inv_I,
                         &Particles::k})
        EXPECT_EQ(a.*field, b.*field) << what;
      EXPECT_EQ(after.plate().y, inside.plate().y) << what;
      EXPECT_EQ(after.neighbour_builds(), inside.neighbour_builds()) << what;
      EXPECT_GT(after.neighbour_builds(), 2) << what;  // the list was rebuilt as the radii grew
      EXPECT_EQ(g_after.dx_per_step(), g_inside.dx_per_step()) << what;
      EXPECT_EQ(after.first_non_finite(), -1) << what;
    }
}

}  // namespace
