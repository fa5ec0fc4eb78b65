// Shared contact-law pieces: the name registry, Mindlin's kappa and the restitution calibration.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "swelldem/dem/contact_laws.hpp"
#include "swelldem/error.hpp"

namespace {
using namespace swelldem::dem;

TEST(ContactLaws, ChosenByName) {
  EXPECT_EQ(contact_law_from_name("hertz_mindlin"), ContactLaw::hertz_mindlin);
  EXPECT_EQ(contact_law_from_name("linear"), ContactLaw::linear);
  EXPECT_EQ(to_string(ContactLaw::linear), "linear");
  try {
    contact_law_from_name("hooke");
    FAIL();
  } catch (const swelldem::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("hertz_mindlin, linear"), std::string::npos) << e.what();
  }
}

TEST(ContactLaws, MindlinKappa) {
  EXPECT_NEAR(kappa(0.3), 2 * 0.7 / 1.7, 1e-15);
  EXPECT_NEAR(kappa(0.0), 1.0, 1e-15);
  EXPECT_THROW(kappa(0.5), swelldem::InputError);
  EXPECT_THROW(kappa(-0.1), swelldem::InputError);
}

// Without the no-attraction clamp, a damped linear oscillator has e = exp(-zeta pi / sqrt(1 - zeta^2)).
// With the clamp the bodies separate earlier, at a lower speed loss, so e must be above that bound;
// for weak damping the two agree closely.
TEST(ContactLaws, LinearRestitutionAgainstTheOscillator) {
  for (double eta : {0.01, 0.1, 0.5}) {
    const double zeta = eta / 2.0;  // damping force eta sqrt(m k) v = 2 zeta sqrt(m k) v
    const double e_osc = std::exp(-zeta * std::numbers::pi / std::sqrt(1 - zeta * zeta));
    const double e = restitution_for_damping(ContactLaw::linear, eta);
    EXPECT_GE(e, e_osc - 1e-6) << eta;
    EXPECT_LT(e, 1.0);
    if (eta <= 0.01) {
      EXPECT_NEAR(e, e_osc, 1e-4);
    }
  }
}

TEST(ContactLaws, CalibrationInvertsTheRestitution) {
  for (auto law : {ContactLaw::hertz_mindlin, ContactLaw::linear})
    for (double e : {0.1, 0.3, 0.5, 0.9, 0.99}) {
      const double eta = damping_for_restitution(law, e);
      EXPECT_GT(eta, 0.0);
      EXPECT_NEAR(restitution_for_damping(law, eta), e, 1e-6) << to_string(law) << " e = " << e;
    }
  EXPECT_EQ(damping_for_restitution(ContactLaw::hertz_mindlin, 1.0), 0.0);
  EXPECT_THROW(damping_for_restitution(ContactLaw::linear, 0.0), swelldem::InputError);
  EXPECT_THROW(damping_for_restitution(ContactLaw::linear, 1.5), swelldem::InputError);
}

TEST(ContactLaws, RestitutionDecreasesWithDamping) {
  double last = 1.0;
  for (double eta : {0.05, 0.2, 0.5, 1.0, 2.0}) {
    const double e = restitution_for_damping(ContactLaw::hertz_mindlin, eta);
    EXPECT_LT(e, last);
    last = e;
  }
}

}  // namespace
