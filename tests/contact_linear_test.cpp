// The linear contact law F_n = k_c delta: table, constant stiffness, energy.
#include <gtest/gtest.h>

#include "swelldem/dem/contact_linear.hpp"

namespace {
using swelldem::dem::LinearSpring;

struct Row {
  double kc, delta, force;
};
const Row kTable[] = {
    {1000.0, 1e-06, 0.001},
    {2000.0, 4.9e-06, 0.0097999999999999997},
    {50000.0, 0.0001, 5},
    {1.0, 0.5, 0.5},
};

TEST(ContactLinear, ForceAndStiffnessTable) {
  for (const Row& r : kTable) {
    for (double rstar : {1e-4, 3e-4, 1.0}) {  // size-independent
      const auto e = LinearSpring::normal(r.kc, rstar, r.delta);
      EXPECT_NEAR(e.force, r.force, 1e-15 * r.force);
      EXPECT_EQ(e.stiffness, r.kc);
    }
  }
}

TEST(ContactLinear, EnergyIsTheIntegralOfTheForce) {
  for (const Row& r : kTable) {
    const double h = 1e-5 * r.delta;
    const double fd = (LinearSpring::energy(r.kc, 0, r.delta + h) - LinearSpring::energy(r.kc, 0, r.delta - h)) / (2 * h);
    EXPECT_NEAR(fd, r.force, 1e-8 * r.force);
  }
  EXPECT_EQ(LinearSpring::exponent, 1.0);
  EXPECT_EQ(LinearSpring::name, "linear");
}

}  // namespace
