// Tests for include/swelldem/material.hpp (eqs. 1–3, mass and inertia).
#include "swelldem/material.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "swelldem/error.hpp"

namespace swelldem {
namespace {

TEST(SwellingLaw, RadiusAtZeroIsR0) {
  const SwellingLaw s(1.0);
  EXPECT_DOUBLE_EQ(s.radius(3.5e-4, 0.0), 3.5e-4);
}

TEST(SwellingLaw, VolumeLinearInX) {
  const SwellingLaw s(0.7);
  const double r0 = 4e-4;
  for (double x : {0.0, 0.1, 0.5, 1.3}) {
    const double r = s.radius(r0, x);
    EXPECT_NEAR(std::pow(r / r0, 3.0), 1.0 + 0.7 * x, 1e-14) << "x = " << x;
  }
}

TEST(SwellingLaw, RadiusIncreasesWithX) {
  const SwellingLaw s(1.0);
  double prev = 0.0;
  for (int i = 0; i <= 100; ++i) {
    const double r = s.radius(1.0, 0.02 * i);
    EXPECT_GT(r, prev);
    prev = r;
  }
}

TEST(SofteningLaw, StiffnessAtZeroIsK0) {
  const SofteningLaw k(4.29e8, 0.01, 12.0);
  EXPECT_DOUBLE_EQ(k.stiffness(0.0), 4.29e8);
}

TEST(SofteningLaw, DecreasesMonotonicallyWithinBounds) {
  const SofteningLaw k(2.0, 0.05, 7.0);
  double prev = k.stiffness(0.0);
  for (int i = 1; i <= 200; ++i) {
    const double v = k.stiffness(0.02 * i);  // up to x = 4, where e^(-gamma x) still shows
    EXPECT_LT(v, prev);
    EXPECT_GT(v, 0.05 * 2.0);  // bounded below by beta_k k0
    EXPECT_LE(v, 2.0);
    prev = v;
  }
  EXPECT_NEAR(k.stiffness(1e3), 0.05 * 2.0, 1e-16);  // k(inf) = beta_k k0
}

TEST(SofteningLaw, BetaOneOrGammaZeroMeansNoSoftening) {
  EXPECT_DOUBLE_EQ(SofteningLaw(3.0, 1.0, 12.0).stiffness(0.4), 3.0);
  EXPECT_DOUBLE_EQ(SofteningLaw(3.0, 0.2, 0.0).stiffness(0.4), 3.0);
}

TEST(SofteningLaw, DerivativeMatchesFiniteDifference) {
  const SofteningLaw k(4.29e8, 0.01, 12.0);
  for (double x : {0.0, 0.05, 0.2, 0.45}) {
    const double h = 1e-6;
    const double fd = (k.stiffness(x + h) - k.stiffness(x - h)) / (2 * h);
    EXPECT_NEAR(k.dstiffness_dx(x), fd, 1e-6 * std::abs(fd)) << "x = " << x;
  }
}

TEST(SwellingLaw, LogRadiusDerivativeMatchesFiniteDifference) {
  const SwellingLaw s(1.0);
  for (double x : {0.0, 0.1, 0.5, 2.0}) {
    const double h = 1e-6;
    const double fd = (std::log(s.radius(1.0, x + h)) - std::log(s.radius(1.0, x - h))) / (2 * h);
    EXPECT_NEAR(s.dlnr_dx(x), fd, 1e-8) << "x = " << x;
  }
  EXPECT_DOUBLE_EQ(SwellingLaw(0.0).dlnr_dx(0.3), 0.0);
  for (double x : {0.0, 0.1, 0.5}) EXPECT_NEAR(s.dlnr_dx(x) * s.dx_for_dlnr(0.01, x), 0.01, 1e-17) << "x = " << x;
}

TEST(GrowthLaw, Eq3ValuesAndInverse) {
  const GrowthLaw g(0.5, 2.0);
  EXPECT_DOUBLE_EQ(g.x(0.0), 0.0);
  EXPECT_NEAR(g.x(2.0), 0.5 * (1.0 - std::exp(-1.0)), 1e-15);
  EXPECT_NEAR(g.x(1e3), 0.5, 1e-15);
  for (double t : {0.1, 1.0, 5.0}) EXPECT_NEAR(g.t_of_x(g.x(t)), t, 1e-12 * t);
  EXPECT_THROW(g.t_of_x(0.5), InputError);
}

TEST(Mass, ProportionalToOnePlusAlphaX) {
  const SwellingLaw s(1.0);
  const double rho = 1300.0, r0 = 3.2e-4;
  const double m0 = sphere_mass(rho, r0);
  EXPECT_NEAR(m0, rho * 4.0 / 3.0 * std::numbers::pi * r0 * r0 * r0, 1e-25);
  for (double x : {0.1, 0.25, 0.5}) EXPECT_NEAR(sphere_mass(rho, s.radius(r0, x)) / m0, 1.0 + x, 1e-13);
}

TEST(Inertia, SolidSphere) {
  EXPECT_DOUBLE_EQ(sphere_inertia(2.0, 3.0), 0.4 * 2.0 * 9.0);
}

// Each invalid parameter is rejected and the message names it and its value.
struct BadParam {
  double k0, beta_k, gamma_k;
  const char* name;
  const char* value;
};

class SofteningLawRejects : public ::testing::TestWithParam<BadParam> {};

TEST_P(SofteningLawRejects, NamesParameterAndValue) {
  const auto& b = GetParam();
  try {
    SofteningLaw(b.k0, b.beta_k, b.gamma_k);
    FAIL() << "accepted " << b.name;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(b.name), std::string::npos) << what;
    EXPECT_NE(what.find(b.value), std::string::npos) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(Material, SofteningLawRejects,
                         ::testing::Values(BadParam{0.0, 0.01, 12, "k0", "0"}, BadParam{-5.0, 0.01, 12, "k0", "-5"},
                                           BadParam{1.0, 0.0, 12, "beta_k", "0"},
                                           BadParam{1.0, 1.5, 12, "beta_k", "1.5"},
                                           BadParam{1.0, -0.1, 12, "beta_k", "-0.1"},
                                           BadParam{1.0, 0.01, -2, "gamma_k", "-2"}));

TEST(Material, RejectsNegativeXAndBadTau) {
  EXPECT_THROW(check_x(-0.1), InputError);
  EXPECT_NO_THROW(check_x(0.0));
  try {
    GrowthLaw(0.5, 0.0);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tau"), std::string::npos);
  }
  try {
    check_x(-0.25);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("x = -0.25"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace swelldem
