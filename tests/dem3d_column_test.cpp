// The paper's 1D system in the 3D cell: two identical spheres stacked on the floor on the cylinder's
// axis under the loaded plate, linear contact, no gravity, no friction, swelling (eq. 1) and
// softening (eq. 2) in quasi-static increments: the centre distance follows eq. 6, as in the 2D
// layer (dem_drivers_test.cpp has the mapping: K(x) = 2 k(x), p = F / (2 r0), eps_n the relative
// change of the centre distance). The cylinder is present and never touched.
#include <cmath>

#include <gtest/gtest.h>

#include "swelldem/dem/growth.hpp"
#include "swelldem/dem/oedometer.hpp"
#include "swelldem/model1d.hpp"

namespace {
using namespace swelldem;
using namespace swelldem::dem;

TEST(Dem3dColumn, TwoParticleColumnReproducesEq6) {
  const double r0 = 0.35e-3, k0 = 1000.0, beta = 0.05, gamma = 12, alpha = 1, F = 0.0105, D = 4e-3;
  Particles p;
  p.add(0.5 * D, r0, 0.5 * D, r0, 1300, k0);
  p.add(0.5 * D, 3 * r0, 0.5 * D, r0, 1300, k0);
  EngineParams q;
  q.law = ContactLaw::linear;
  q.gx = q.gy = 0;
  q.mu = q.mu_wall = 0;
  q.restitution = 0.3;
  q.local_damping = 0.5;
  q.walls = Walls{false, false, true, D, k0, true};
  Engine e(q, p);
  e.plate() = Plate{true, 4 * r0, 0.0, 1e-6, F, 0.0};
  Growth growth(SwellingLaw(alpha), SofteningLaw(k0, beta, gamma), e.particles());
  const Model1d model(Model1dParams{2 * k0, beta, gamma, alpha, F / (2 * r0)});
  ASSERT_EQ(model.analyse(0.5).regime, Regime::dilation_compaction);

  double d0 = 0;
  int checked = 0;
  for (int i = 0; i <= 20; ++i) {
    const double x = 0.5 * i / 20.0;
    growth.apply(e, x);
    const RelaxResult r = relax(e, 1e-12, 2'000'000);
    ASSERT_TRUE(r.converged) << "x = " << x << " unbalanced " << r.unbalanced;
    const double d = e.particles().y[1] - e.particles().y[0];
    if (i == 0) {
      d0 = d;
      EXPECT_NEAR((2 * r0 - d) / 2, F / (2 * k0), 1e-9 * F / (2 * k0));  // eq. 4 at x = 0: u0 = F / K0
      continue;
    }
    EXPECT_NEAR((d - d0) / d0, model.eps_n(x), 1e-6) << "x = " << x;  // eq. 5 against eq. 6
    ++checked;
  }
  EXPECT_EQ(checked, 20);
  EXPECT_EQ(e.stats().wall_contacts, 2);  // the floor and the plate: never the cylinder
}

}  // namespace
