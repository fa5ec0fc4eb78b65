// The hertz_mindlin contact law: table of (k_c, R*, overlap) -> (force, stiffness), the tangent
// stiffness against a finite difference of the force, the energy against the force, and the
// 3/2 power law.
#include <cmath>

#include <gtest/gtest.h>

#include "swelldem/dem/contact_hertz_mindlin.hpp"

namespace {
using swelldem::dem::HertzMindlin;

struct Row {
  double kc, rstar, delta, force, stiffness;
};
// Values from F = (4/3) k_c sqrt(R*) delta^(3/2), k_n = 2 k_c sqrt(R* delta), evaluated separately
// (Python, double precision): default-scene particles (k0 = 4.29e8 N/m², r = 0.35 mm), a softened
// contact (k = 0.0125 k0), a unit case, a stiff one.
const Row kTable[] = {
    {429000000.0, 0.000175, 1e-06, 0.0075668487496447275, 11350.273124467094},
    {429000000.0, 0.00035, 1e-05, 0.33839976359329815, 50759.964538994711},
    {5362500.0, 0.0002, 0.0001, 0.10111626970967631, 1516.7440456451445},
    {1.0, 1.0, 1.0, 1.3333333333333333, 2},
    {2000000000.0, 0.0003125, 3.125e-05, 8.2350980733551538, 395284.70752104744},
};

TEST(ContactHertzMindlin, ForceAndStiffnessTable) {
  for (const Row& r : kTable) {
    const auto e = HertzMindlin::normal(r.kc, r.rstar, r.delta);
    EXPECT_NEAR(e.force, r.force, 1e-14 * r.force) << r.kc << " " << r.rstar << " " << r.delta;
    EXPECT_NEAR(e.stiffness, r.stiffness, 1e-14 * r.stiffness) << r.kc << " " << r.rstar << " " << r.delta;
  }
}

TEST(ContactHertzMindlin, StiffnessIsTheDerivativeOfTheForce) {
  for (const Row& r : kTable) {
    const double h = 1e-5 * r.delta;
    const double fd = (HertzMindlin::normal(r.kc, r.rstar, r.delta + h).force -
                       HertzMindlin::normal(r.kc, r.rstar, r.delta - h).force) /
                      (2 * h);
    EXPECT_NEAR(HertzMindlin::normal(r.kc, r.rstar, r.delta).stiffness, fd, 1e-8 * fd);
  }
}

TEST(ContactHertzMindlin, EnergyIsTheIntegralOfTheForce) {
  for (const Row& r : kTable) {
    const double h = 1e-5 * r.delta;
    const double fd = (HertzMindlin::energy(r.kc, r.rstar, r.delta + h) - HertzMindlin::energy(r.kc, r.rstar, r.delta - h)) /
                      (2 * h);
    EXPECT_NEAR(fd, r.force, 1e-8 * r.force);
  }
}

TEST(ContactHertzMindlin, ThreeHalvesPowerAndRootRadius) {
  const auto a = HertzMindlin::normal(1e8, 2e-4, 1e-6);
  EXPECT_NEAR(HertzMindlin::normal(1e8, 2e-4, 4e-6).force / a.force, 8.0, 1e-12);  // 4^(3/2)
  EXPECT_NEAR(HertzMindlin::normal(1e8, 8e-4, 1e-6).force / a.force, 2.0, 1e-12);  // sqrt(4)
  EXPECT_NEAR(HertzMindlin::normal(3e8, 2e-4, 1e-6).force / a.force, 3.0, 1e-12);  // linear in k_c
  EXPECT_EQ(HertzMindlin::exponent, 1.5);
  EXPECT_EQ(HertzMindlin::name, "hertz_mindlin");
}

}  // namespace
