// Tests for include/swelldem/model1d.hpp: eq. 6 against its definition
// (eqs. 1, 2, 4, 5), eq. 7 against a finite difference of eq. 6, eq. 8
// against eq. 7 at 0, the sign change of the slope at p_hat (eq. 9), regimes.
#include "swelldem/model1d.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "swelldem/error.hpp"

namespace swelldem {
namespace {

std::vector<Model1dParams> parameter_grid() {
  std::vector<Model1dParams> grid;
  for (double K0 : {1.0, 3.7e3, 4.29e8})
    for (double beta : {1e-3, 0.01, 0.3, 1.0})
      for (double gamma : {0.0, 1.0, 12.0, 60.0})
        for (double alpha : {0.5, 1.0, 2.0})
          for (double p_frac : {0.0, 1e-3, 0.05, 0.3, 0.49}) grid.push_back({K0, beta, gamma, alpha, p_frac * K0});
  return grid;
}

TEST(Model1d, Eq6EqualsEq5FromDefinitions) {
  int checked = 0;
  for (const auto& q : parameter_grid()) {
    const Model1d m(q);
    for (double x : {0.0, 0.01, 0.1, 0.25, 0.5, 1.0, 2.0}) {
      // r0 drops out of eq. 6; use two radii to show it.
      for (double r0 : {1.0, 3.5e-4}) {
        const double direct = m.eps_n_from_definition(x, r0);
        const double closed = m.eps_n(x);
        const double scale = std::max({std::abs(direct), m.eps_swelling(x), m.eps_softening(x), 1e-300});
        EXPECT_LE(std::abs(closed - direct), 1e-12 * scale)
            << "K0=" << q.K0 << " beta=" << q.beta_K << " gamma=" << q.gamma_K << " alpha=" << q.alpha_r
            << " p=" << q.p << " x=" << x << " r0=" << r0 << " closed=" << closed << " direct=" << direct;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 5000);
}

TEST(Model1d, Eq7EqualsFiniteDifferenceOfEq6) {
  for (const auto& q : parameter_grid()) {
    const Model1d m(q);
    for (double x : {0.01, 0.1, 0.3, 0.5, 1.5}) {
      const double h = 1e-5 * std::max(1.0, 1.0 / (1.0 + q.gamma_K));
      const double fd = (m.eps_n(x + h) - m.eps_n(x - h)) / (2.0 * h);
      // Central difference error ~ h² f''' / 6; f''' ~ gamma³ times the slope scale.
      const double scale = std::abs(fd) + q.K0 / (q.K0 - 2 * q.p) * (1.0 + q.gamma_K);
      EXPECT_NEAR(m.deps_dx(x), fd, 1e-6 * scale) << "gamma=" << q.gamma_K << " beta=" << q.beta_K << " x=" << x;
    }
  }
}

TEST(Model1d, Eq8EqualsEq7AtZero) {
  for (const auto& q : parameter_grid()) {
    const Model1d m(q);
    EXPECT_NEAR(m.deps_dx0(), m.deps_dx(0.0), 1e-13 * (1.0 + std::abs(m.deps_dx0())));
  }
}

TEST(Model1d, SlopeChangesSignExactlyAtPHat) {
  for (double gamma : {1.0, 12.0, 40.0})
    for (double beta : {0.001, 0.01, 0.5}) {
      const double K0 = 2.5;
      const double p_hat = Model1d::p_hat(K0, beta, gamma, 1.0);
      ASSERT_LT(2 * p_hat, K0);
      const Model1d below({K0, beta, gamma, 1.0, p_hat * (1.0 - 1e-9)});
      const Model1d above({K0, beta, gamma, 1.0, p_hat * (1.0 + 1e-9)});
      EXPECT_GT(below.deps_dx0(), 0.0) << "gamma=" << gamma << " beta=" << beta;
      EXPECT_LT(above.deps_dx0(), 0.0) << "gamma=" << gamma << " beta=" << beta;
    }
}

TEST(Model1d, PHatFormula) {
  // eq. 9 by hand: alpha_r K0 / (6 (1 - beta) gamma) = 1 / (6 * 0.99 * 12)
  EXPECT_NEAR(Model1d::p_hat(1.0, 0.01, 12.0, 1.0), 1.0 / 71.28, 1e-15);
}

// Hand-computed cases. Default parameters (beta 0.01, gamma 12, alpha 1,
// x_max 0.5): p_hat = 0.014029.
TEST(Model1dRegime, ZeroLoadOnlyDilates) {
  const auto s = Model1d({1.0, 0.01, 12.0, 1.0, 0.0}).analyse(0.5);
  EXPECT_EQ(s.regime, Regime::dilation);
  EXPECT_DOUBLE_EQ(s.peak_x, 0.5);
  // With p = 0 eq. 6 is the pure swelling term: 1.5^(1/3) - 1.
  EXPECT_NEAR(s.final_eps, std::cbrt(1.5) - 1.0, 1e-15);
}

TEST(Model1dRegime, TenthOfPHatDilatesThenCompacts) {
  const double p_hat = Model1d::p_hat(1.0, 0.01, 12.0, 1.0);
  const Model1d m({1.0, 0.01, 12.0, 1.0, p_hat / 10});
  const auto s = m.analyse(0.5);
  EXPECT_EQ(s.regime, Regime::dilation_compaction);
  EXPECT_GT(s.peak_x, 0.0);
  EXPECT_LT(s.peak_x, 0.5);
  EXPECT_NEAR(m.deps_dx(s.peak_x), 0.0, 1e-12);  // the peak is a root of eq. 7
  EXPECT_GT(s.peak_eps, 0.0);
  EXPECT_LT(s.final_eps, s.peak_eps);
}

TEST(Model1dRegime, AbovePHatCompacts) {
  const double p_hat = Model1d::p_hat(1.0, 0.01, 12.0, 1.0);
  const auto s = Model1d({1.0, 0.01, 12.0, 1.0, 2 * p_hat}).analyse(0.5);
  EXPECT_EQ(s.regime, Regime::compaction);
  EXPECT_DOUBLE_EQ(s.peak_x, 0.0);
  EXPECT_LT(s.final_eps, 0.0);
}

TEST(Model1dRegime, NoSofteningNeverCompacts) {
  const auto s = Model1d({1.0, 1.0, 12.0, 1.0, 0.4}).analyse(0.5);
  EXPECT_EQ(s.regime, Regime::dilation);
}

TEST(Model1dRegime, LateRedilationIsReported) {
  // Softening finishes early (gamma 60) and the swelling term wins again.
  const Model1d m({1.0, 0.01, 60.0, 1.0, 0.001});
  const auto s = m.analyse(1.0);
  EXPECT_EQ(s.regime, Regime::dilation_compaction);
  ASSERT_GT(s.redilation_x, s.peak_x);
  EXPECT_GT(m.eps_n(1.0), m.eps_n(s.redilation_x));
}

TEST(Model1d, RejectsK0NotAboveTwoP) {
  for (double p : {0.5, 0.7}) {
    try {
      Model1d({1.0, 0.01, 12.0, 1.0, p});
      FAIL() << "accepted p = " << p;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("K0 > 2p"), std::string::npos) << what;
      EXPECT_NE(what.find("K0 = 1"), std::string::npos) << what;
    }
  }
  EXPECT_THROW(Model1d({1.0, 0.0, 12.0, 1.0, 0.1}), InputError);
  EXPECT_THROW(Model1d({1.0, 0.01, 12.0, 1.0, -0.1}), InputError);
}

TEST(RegimeMap, MatchesPointwiseAnalysisAndPHat) {
  RegimeMapSpec spec;
  spec.n_p = 7;
  spec.n_gamma = 5;
  const auto cells = regime_map(spec);
  ASSERT_EQ(cells.size(), 35u);
  for (const auto& c : cells) {
    const auto s = Model1d({1.0, spec.beta_K, c.gamma_K, spec.alpha_r, c.p_over_K0}).analyse(spec.x_max);
    EXPECT_EQ(c.summary.regime, s.regime);
    // Above p_hat always compaction, below never.
    const double p_hat = Model1d::p_hat(1.0, spec.beta_K, c.gamma_K, spec.alpha_r);
    EXPECT_EQ(c.summary.regime == Regime::compaction, c.p_over_K0 >= p_hat) << c.p_over_K0 << " " << p_hat;
  }
  EXPECT_NEAR(cells.front().p_over_K0, spec.p_over_K0_min, 1e-18);
  EXPECT_NEAR(cells.back().p_over_K0, spec.p_over_K0_max, 1e-15);
  EXPECT_NEAR(cells.back().gamma_K, spec.gamma_max, 1e-12);
}

}  // namespace
}  // namespace swelldem
