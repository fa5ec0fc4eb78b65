// Tests for include/swelldem/workflow/parameter_draws.hpp.
#include "swelldem/workflow/parameter_draws.hpp"

#include <cmath>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

namespace swelldem {
namespace {

TEST(SampleParameters, ReproducesMeanAndCovariance) {
  const SofteningLaw fitted(4.29e8, 0.5, 12.0);
  const Eigen::Vector3d mean = as_vector(fitted);
  Eigen::Matrix3d cov;
  cov << 4e14, 0, 2e6,  //
      0, 1e-4, 0,      //
      2e6, 0, 0.25;
  const int n = 20000;
  std::vector<Eigen::Vector3d> draws;
  for (const SofteningLaw& law : sample_parameters(fitted, cov, n, 42)) draws.push_back(as_vector(law));
  ASSERT_EQ(draws.size(), static_cast<std::size_t>(n));
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  for (const auto& d : draws) m += d;
  m /= n;
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  for (const auto& d : draws) c += (d - m) * (d - m).transpose();
  c /= (n - 1);
  // Standard error of a sample mean is sd/sqrt(n): allow 4 of them.
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(m[i], mean[i], 4.0 * std::sqrt(cov(i, i) / n)) << i;
    EXPECT_NEAR(c(i, i), cov(i, i), 4.0 * cov(i, i) * std::sqrt(2.0 / n)) << i;
  }
  const double rho = c(0, 2) / std::sqrt(c(0, 0) * c(2, 2));
  EXPECT_NEAR(rho, 2e6 / std::sqrt(4e14 * 0.25), 0.03);
}

TEST(SampleParameters, SameSeedSameDrawsAndFixedStaysFixed) {
  const SofteningLaw mean(1e8, 0.01, 12.0);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  cov(0, 0) = 1e14;
  cov(2, 2) = 1.0;
  const auto a = sample_parameters(mean, cov, 50, 7);
  const auto b = sample_parameters(mean, cov, 50, 7);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i], b[i]);
    EXPECT_EQ(a[i].beta_k, 0.01);
  }
  EXPECT_NE(sample_parameters(mean, cov, 1, 8)[0], a[0]);
}

TEST(SampleParameters, DrawsStayWithinBounds) {
  const SofteningLaw mean(1.0, 0.98, 0.1);
  const Eigen::Matrix3d cov = Eigen::Vector3d(0.04, 0.0004, 0.01).asDiagonal();
  for (const auto& d : sample_parameters(mean, cov, 2000, 3)) {
    EXPECT_GT(d.k0, 0.0);
    EXPECT_GT(d.beta_k, 0.0);
    EXPECT_LE(d.beta_k, 1.0);
    EXPECT_GE(d.gamma_k, 0.0);
  }
}

}  // namespace
}  // namespace swelldem
