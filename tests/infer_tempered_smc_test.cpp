// Tests of tempered sequential Monte Carlo (include/swelldem/infer/tempered_smc.hpp) against closed
// forms: the moments of a Gaussian likelihood under a flat prior, the weights of two separated modes
// (which a chain started in one mode does not find), and systematic resampling's counts.
#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "swelldem/error.hpp"
#include "swelldem/infer/tempered_smc.hpp"

namespace swelldem::infer {
namespace {

TEST(InferTemperedSmc, MatchesTheMomentsOfAGaussianInsideAWideBox) {
  // L ∝ N(z; m, diag(s²)) with the box 12 sds wide on each side: the posterior is that Gaussian.
  const Eigen::Vector2d m(1.0, -2.0), s(0.3, 0.05);
  const LogDensity f = [&](const Eigen::VectorXd& z) { return -0.5 * (z - m).cwiseQuotient(s).squaredNorm(); };
  SmcOptions o;
  o.seed = 11;
  const PosteriorSamples p = tempered_smc(f, m - 12 * s, m + 12 * s, o);
  ASSERT_EQ(p.z.rows(), o.particles);
  const double n = o.particles;
  for (Eigen::Index j = 0; j < 2; ++j) {
    const double mean = p.z.col(j).mean();
    const double sd = std::sqrt((p.z.col(j).array() - mean).square().sum() / (n - 1));
    // Monte Carlo error of a mean of n draws that are correlated by resampling: a few times s/√n.
    EXPECT_NEAR(mean, m[j], 5.0 * s[j] / std::sqrt(n / 4));
    EXPECT_NEAR(sd, s[j], 5.0 * s[j] / std::sqrt(2 * n / 4));
  }
  EXPECT_DOUBLE_EQ(p.log_density[0], f(p.z.row(0).transpose()));
}

TEST(InferTemperedSmc, FindsBothOfTwoSeparatedModesWithTheirWeights) {
  // 0.3 N(−3, 0.2²) + 0.7 N(3, 0.2²) on [−6, 6]: 30 sds apart, no chain crosses; the particles
  // from the prior split 30 : 70 (binomial sd of the share with n/4 effective draws ≈ 0.015).
  const LogDensity f = [](const Eigen::VectorXd& z) {
    const double a = 0.3 * std::exp(-0.5 * std::pow((z[0] + 3.0) / 0.2, 2));
    const double b = 0.7 * std::exp(-0.5 * std::pow((z[0] - 3.0) / 0.2, 2));
    return std::log(a + b);
  };
  SmcOptions o;
  o.seed = 5;
  const PosteriorSamples p = tempered_smc(f, Eigen::VectorXd::Constant(1, -6.0), Eigen::VectorXd::Constant(1, 6.0), o);
  const double left = (p.z.col(0).array() < 0.0).cast<double>().mean();
  EXPECT_NEAR(left, 0.3, 0.06);
}

TEST(InferTemperedSmc, RefusesALikelihoodWithoutSupport) {
  const LogDensity f = [](const Eigen::VectorXd&) { return -std::numeric_limits<double>::infinity(); };
  EXPECT_THROW(tempered_smc(f, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1), SmcOptions{}), NumericalError);
}

TEST(InferSystematicResample, RepeatsEachIndexFloorOrCeilOfNTimesItsWeight) {
  const Eigen::Vector4d w(0.1, 0.45, 0.05, 0.4);
  for (double u : {0.0, 0.37, 0.99}) {
    const std::vector<int> pick = systematic_resample(w, u);
    ASSERT_EQ(pick.size(), 4U);
    EXPECT_TRUE(std::is_sorted(pick.begin(), pick.end()));
    for (int i = 0; i < 4; ++i) {
      const auto count = static_cast<double>(std::count(pick.begin(), pick.end(), i));
      EXPECT_GE(count, std::floor(4 * w[i]));
      EXPECT_LE(count, std::ceil(4 * w[i]));
    }
  }
}

}  // namespace
}  // namespace swelldem::infer
