// The paper's 1D system run through the DEM engine: two identical spheres stacked between the
// floor and the loaded plate, linear contact, no gravity, no friction, swelling (eq. 1) and
// softening (eq. 2) in quasi-static increments. The centre distance must follow eq. 6, in the 2D
// layer and in the 3D cell (the spheres on the cylinder's axis: the cylinder is present and never
// touched).
//
// Mapping (paper Fig. 3): the centre distance is 2 [r(x) - u(x)], so u is the overlap per
// particle and the contact's total overlap is delta = 2u. The linear law F = k_c delta with
// k_c = harmonic mean of two equal stiffnesses = k(x) gives F = 2 k(x) u: the 1D model's
// K(x) u = 2 r0 p = F holds with K(x) = 2 k(x) (so K0 = 2 k0, beta_K = beta_k, gamma_K = gamma_k)
// and p = F / (2 r0). eps_n (eq. 5) is the relative change of the centre distance.
#include <cmath>

#include <gtest/gtest.h>

#include "swelldem/dem/oedometer.hpp"
#include "swelldem/dem/growth.hpp"
#include "swelldem/model1d.hpp"

namespace {
using namespace swelldem;
using namespace swelldem::dem;

class TwoParticleColumn : public ::testing::TestWithParam<int> {};  // the dimension

TEST_P(TwoParticleColumn, ReproducesEq6) {
  const double r0 = 0.35e-3, k0 = 1000.0, beta = 0.05, gamma = 12, alpha = 1, F = 0.0105, D = 4e-3;
  const bool three = GetParam() == 3;
  Particles p;
  EngineParams q;
  if (three) {
    p.add(0.5 * D, r0, 0.5 * D, r0, 1300, k0);
    p.add(0.5 * D, 3 * r0, 0.5 * D, r0, 1300, k0);
    q.walls = Walls{false, false, true, D, k0, true};
  } else {
    p.add(5e-3, r0, r0, 1300, k0);
    p.add(5e-3, 3 * r0, r0, 1300, k0);
    q.walls.bottom = true;
    q.walls.k = k0;
  }
  q.law = ContactLaw::linear;
  q.gx = q.gy = 0;
  q.mu = q.mu_wall = 0;
  q.restitution = 0.3;
  q.local_damping = 0.5;
  Engine e(q, p);
  e.plate() = Plate{true, 4 * r0, 0.0, 1e-6, F, 0.0};
  Growth growth(SwellingLaw(alpha), SofteningLaw(k0, beta, gamma), e.particles());
  const Model1d model(Model1dParams{2 * k0, beta, gamma, alpha, F / (2 * r0)});
  ASSERT_EQ(model.analyse(0.5).regime, Regime::dilation_compaction);  // the interesting case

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
    const double eps = (d - d0) / d0;  // eq. 5
    EXPECT_NEAR(eps, model.eps_n(x), 1e-6) << "x = " << x;
    ++checked;
  }
  EXPECT_EQ(checked, 20);
  EXPECT_EQ(e.stats().wall_contacts, 2);  // the floor and the plate (in 3D: never the cylinder)
}

INSTANTIATE_TEST_SUITE_P(DemDrivers, TwoParticleColumn, ::testing::Values(2, 3),
                         [](const ::testing::TestParamInfo<int>& info) { return info.param == 3 ? "Cell3d" : "Layer2d"; });

}  // namespace
