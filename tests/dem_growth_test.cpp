// The growth hook: eqs. 1 and 2 applied to every particle, constant density, walls untouched.
#include <cmath>
#include <numbers>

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

}  // namespace
