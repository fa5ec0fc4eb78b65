// The growth hook: eqs. 1 and 2 applied to every particle, constant density, walls untouched; the
// radii's growth counted against the Verlet skin.
#include <cmath>
#include <numbers>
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

// A row of 40 spheres at rest, no gravity, 0.12 mm apart: farther than the skin (0.15 of the
// diameter, 0.09 mm), so no pair is listed. They grow in place until neighbours overlap by
// 0.02 mm. The list must be rebuilt from the radii's growth alone (nothing moves before the
// first contact): every overlapping pair is then a contact, in 2D and 3D.
TEST(DemGrowth, RadiiGrowingIntoContactRebuildTheList) {
  const double r = 0.3e-3, gap = 0.12e-3, r_end = r + 0.5 * gap + 0.01e-3;
  const double volume_end = std::pow(r_end / r, 3.0);  // eq. 1 with alpha_r = 1: 1 + x
  for (int dimension : {2, 3}) {
    Particles p;
    for (int i = 0; i < 40; ++i) {
      const double x = 1e-3 + i * (2 * r + gap);
      if (dimension == 2) p.add(x, 1e-3, r, 1300, 4.29e8);
      else p.add(x, 1e-3, 1e-3, r, 1300, 4.29e8);
    }
    EngineParams q;
    q.gy = 0.0;
    Engine e(q, p);
    Growth g(SwellingLaw(1.0), SofteningLaw(4.29e8, 1.0, 0.0), e.particles());
    e.step();
    EXPECT_EQ(e.pair_count(), 0u) << dimension << "D";
    const int steps = 50;
    for (int k = 1; k <= steps; ++k) {
      g.apply(e, (volume_end - 1.0) * k / steps);
      e.step();
    }
    const Particles& s = e.particles();
    long overlapping = 0;  // from the positions and radii
    for (std::size_t i = 0; i + 1 < s.size(); ++i)
      overlapping += std::hypot(s.x[i + 1] - s.x[i], s.y[i + 1] - s.y[i], dimension == 3 ? s.z[i + 1] - s.z[i] : 0.0) <
                     s.r[i] + s.r[i + 1];
    EXPECT_EQ(overlapping, 39) << dimension << "D";
    EXPECT_EQ(e.stats().pair_contacts, overlapping) << dimension << "D";
  }
}

}  // namespace
