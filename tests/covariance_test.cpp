// The fit's uncertainty against closed forms. With beta_k and gamma_k fixed, eq. 2 is linear in
// k0: k(x) = k0 g(x), g(x) = beta_k + (1 - beta_k) e^(-gamma_k x), and the two-stage fit with
// weights 1/SE^2 is weighted least squares with the solution and variance written by hand,
//   k0 = sum w m g / sum w g^2,  var(k0) = q / (G - 1) / sum w g^2,  q = sum w (m - k0 g)^2,
// (w = 1/SE_g^2 of group g's mean m, the covariance scaled by the group-level reduced chi^2),
// and the 95 % interval is k0 +- t(G - 1, 0.975) sd. Uniform weights give the ordinary least
// squares of the group means: var(k0) = s^2 / sum g^2 with s^2 = sum (m - k0 g)^2 / (G - 1).
#include <cmath>

#include <boost/math/distributions/students_t.hpp>
#include <gtest/gtest.h>

#include "swelldem/fit/stiffness_fit.hpp"
#include "swelldem/fit/synthetic.hpp"

namespace swelldem::fit {
namespace {

struct ByHand {
  double k0, sd;
};

ByHand linear_fit(const CompressionData& d, double beta, double gamma, bool uniform) {
  double a = 0, b = 0;
  for (const auto& g : d.groups) {
    const double w = uniform ? 1.0 : 1.0 / (g.se * g.se);
    const double gx = beta + (1 - beta) * std::exp(-gamma * g.x);
    a += w * g.mean * gx;
    b += w * gx * gx;
  }
  const double k0 = a / b;
  double q = 0;
  for (const auto& g : d.groups) {
    const double w = uniform ? 1.0 : 1.0 / (g.se * g.se);
    const double r = g.mean - k0 * (beta + (1 - beta) * std::exp(-gamma * g.x));
    q += w * r * r;
  }
  const double dof = static_cast<double>(d.groups.size()) - 1.0;
  return {k0, std::sqrt(q / dof / b)};
}

FitOptions linear_options(double beta, double gamma, Weights weights) {
  FitOptions o;
  o.fixed = {.k0 = std::nullopt, .beta_k = beta, .gamma_k = gamma};
  o.choose_beta = false;
  o.weights = weights;
  return o;
}

TEST(Covariance, LinearCaseIsWeightedLeastSquaresInClosedForm) {
  SyntheticOptions other;  // another design: other seed, scatter and softening
  other.seed = 99;
  other.cv_dry = 0.4;
  other.gamma_k = 8.0;
  for (const SyntheticOptions& design : {SyntheticOptions{}, other}) {
    const auto data = make_compression_data(synthesize_compression(design), {});
    for (Weights weights : {Weights::standard_error, Weights::uniform}) {
      const bool uniform = weights == Weights::uniform;
      const FitResult r = fit_stiffness(data, linear_options(0.01, 12.0, weights));
      const ByHand h = linear_fit(data, 0.01, 12.0, uniform);
      EXPECT_NEAR(r.k0(), h.k0, 1e-9 * h.k0) << uniform;
      EXPECT_NEAR(r.parameters.k0.se, h.sd, 1e-6 * h.sd) << uniform;
      const double dof = static_cast<double>(data.groups.size()) - 1.0;
      const double t = boost::math::quantile(boost::math::students_t(dof), 0.975);
      EXPECT_NEAR(r.parameters.k0.ci_low, h.k0 - t * h.sd, 1e-6 * h.sd) << uniform;
      EXPECT_NEAR(r.parameters.k0.ci_high, h.k0 + t * h.sd, 1e-6 * h.sd) << uniform;
      EXPECT_EQ(r.parameters.gamma_k.se, 0.0);  // fixed
    }
  }
}

}  // namespace
}  // namespace swelldem::fit
