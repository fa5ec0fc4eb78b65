// The ensemble prediction: the same bits for any thread count, members that differ in packing and
// parameters (fixed ones fixed), a band that holds its mean and collapses when every member is
// the same, and a band that covers a measurement drawn from the model's own predictive
// distribution while it misses one shifted by a few band widths.
#include "swelldem/workflow/ensemble_run.hpp"

#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "swelldem/error.hpp"
#include "swelldem/random.hpp"
#include "swelldem/report/run_report.hpp"

namespace swelldem {
namespace {

dem::Scene small_scene() {
  dem::Scene s;
  s.n_particles = 40;
  s.driver = dem::Driver::quasi_static;
  s.qs_tolerance = 1e-2;
  s.curve_points = 10;
  return s;
}

// k0 uncertain by 5 %, gamma_k by 0.5, correlated; beta_k fixed.
Eigen::Matrix3d covariance() {
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  c(0, 0) = std::pow(0.05 * 4.29e8, 2);
  c(2, 2) = 0.25;
  c(0, 2) = c(2, 0) = 0.5 * std::sqrt(c(0, 0) * c(2, 2));
  return c;
}
const SofteningLaw kFitted(4.29e8, 0.01, 12.0);

TEST(PredictEnsemble, SameBitsForAnyThreadCountAndMembersDiffer) {
  EnsembleOptions o;
  o.members = 4;
  o.threads = 1;
  const auto one = predict_ensemble(small_scene(), kFitted, covariance(), o);
  o.threads = 2;
  const auto two = predict_ensemble(small_scene(), kFitted, covariance(), o);
  ASSERT_EQ(one.members.size(), 4u);
  ASSERT_TRUE(one.stopped.empty());
  std::set<std::uint64_t> seeds;
  std::set<double> k0s;
  for (std::size_t i = 0; i < one.members.size(); ++i) {
    const auto& a = one.members[i];
    const auto& b = two.members[i];
    EXPECT_EQ(a.index, static_cast<int>(i));
    EXPECT_EQ(report::curve_csv(a.run), report::curve_csv(b.run));
    EXPECT_EQ(report::curve_csv(*a.at_fit), report::curve_csv(*b.at_fit));
    EXPECT_EQ(a.parameters, b.parameters);
    EXPECT_EQ(a.parameters.beta_k, 0.01);  // fixed stays fixed
    seeds.insert(a.packing_seed);
    k0s.insert(a.parameters.k0);
  }
  EXPECT_EQ(seeds.size(), 4u);  // a new packing per member
  EXPECT_EQ(k0s.size(), 4u);    // a new draw per member
  EXPECT_EQ(one.band.mean, two.band.mean);
  EXPECT_EQ(one.band.sd, two.band.sd);
  for (std::size_t k = 0; k < one.band.x.size(); ++k) {
    EXPECT_LE(one.band.lo[k], one.band.mean[k]);
    EXPECT_GE(one.band.hi[k], one.band.mean[k]);
    EXPECT_NEAR(one.parameter_sd[k] * one.parameter_sd[k],
                std::max(0.0, one.band.sd[k] * one.band.sd[k] - one.packing_band->sd[k] * one.packing_band->sd[k]),
                1e-15);
  }
  EXPECT_GT(one.band.sd.back(), 0.0);
}

TEST(PredictiveBand, CollapsesWhenEveryMemberIsTheSame) {
  const PredictedCurve c = make_predicted_curve({0.0, 0.1, 0.2}, {0.0, 0.03, 0.05});
  const PredictiveBand b = predictive_band({c, c, c, c}, {0.0, 0.05, 0.1, 0.2, 0.3});
  ASSERT_EQ(b.x.size(), 4u);  // 0.3 is outside every member: no extrapolation
  for (std::size_t k = 0; k < b.x.size(); ++k) {
    EXPECT_EQ(b.sd[k], 0.0);
    EXPECT_EQ(b.lo[k], b.mean[k]);
    EXPECT_EQ(b.hi[k], b.mean[k]);
  }
  EXPECT_NEAR(b.mean[1], 0.015, 1e-15);
}

// Normal samples: the band is mean ± t(N−1, 0.975) sd sqrt(1 + 1/N); for N = 5, t = 2.776.
TEST(PredictiveBand, IsThePredictionIntervalOfOneMoreMember) {
  std::vector<PredictedCurve> curves;
  for (double v : {1.0, 2.0, 3.0, 4.0, 5.0}) curves.push_back(make_predicted_curve({0.0, 1.0}, {0.0, v}));
  const PredictiveBand b = predictive_band(curves, {0.0, 1.0});
  EXPECT_EQ(b.sd[0], 0.0);
  EXPECT_NEAR(b.mean[1], 3.0, 1e-15);
  EXPECT_NEAR(b.sd[1], std::sqrt(2.5), 1e-15);
  EXPECT_NEAR(b.factor, 2.7764451051977987 * std::sqrt(1.2), 1e-9);
  EXPECT_NEAR(b.hi[1] - b.mean[1], b.factor * std::sqrt(2.5), 1e-12);
}

// With a measurement's noise σ the half-width is t(N−1, 0.975) sqrt(sd² (1 + 1/N) + σ²): the same
// five members (sd² = 2.5 at x = 1, 0 at x = 0), σ = 0.5, t(4, 0.975) = 2.7764451051977987.
TEST(PredictiveBand, WithMeasurementNoiseIsTheIntervalForOneMeasuredPoint) {
  std::vector<PredictedCurve> curves;
  for (double v : {1.0, 2.0, 3.0, 4.0, 5.0}) curves.push_back(make_predicted_curve({0.0, 0.5, 1.0}, {0.0, v, v}));
  const PredictiveBand dem = predictive_band(curves, {0.0, 0.5, 1.0});
  const PredictiveBand b = with_measurement_noise(dem, 0.5);
  const double t = 2.7764451051977987, spread = std::sqrt(2.5 * 1.2 + 0.25);  // 3.0 + 0.25 under the root
  EXPECT_NEAR(b.hi[0] - b.mean[0], t * 0.5, 1e-9);  // members agree: the noise alone
  EXPECT_NEAR(b.hi[2] - b.mean[2], t * spread, 1e-9);
  EXPECT_NEAR(b.mean[2] - b.lo[2], t * spread, 1e-9);
  EXPECT_EQ(b.mean, dem.mean);
  EXPECT_EQ(b.sd, dem.sd);
  // No noise: the band as it was, bit for bit.
  const PredictiveBand same = with_measurement_noise(dem, 0.0);
  EXPECT_EQ(same.lo, dem.lo);
  EXPECT_EQ(same.hi, dem.hi);
  EXPECT_THROW(with_measurement_noise(dem, -1e-3), InputError);
  // Points 2.7 total sd above the mean: z = 2.7 and, since t(4) > 2.7, inside; without the noise
  // term the same points lie outside the narrower band.
  MeasuredCurve m;
  m.file = "two points";
  m.x = {0.5, 1.0};
  m.dh_h0 = {3.0 + 2.7 * spread, 3.0 + 2.7 * spread};  // 4.87 above: beyond t sqrt(2.5 * 1.2) = 4.81
  m.line = {2, 3};
  CompareOptions co;
  co.x_max = 1.0;
  const BandComparison c = compare_with_band(m, b, co);
  ASSERT_EQ(c.points.size(), 2u);
  for (const BandPoint& p : c.points) {
    EXPECT_NEAR(p.z, 2.7, 1e-9);
    EXPECT_TRUE(p.inside);
  }
  EXPECT_EQ(compare_with_band(m, dem, co).inside_fraction, 0.0);
}

// A "measured" curve from the model's own predictive distribution — another packing, parameters
// drawn from the same covariance with another seed, no noise — lies inside the band at most
// points; the same curve shifted by three half-widths of the band at its end does not.
TEST(PredictEnsemble, CoversAMemberOfItsOwnPredictiveDistribution) {
  dem::Scene s = small_scene();
  s.n_particles = 100;  // about four layers: 40 particles can collapse as a whole
  EnsembleOptions o;
  o.members = 8;
  o.threads = 2;
  o.split_sources = false;
  const auto e = predict_ensemble(s, kFitted, covariance(), o);
  ASSERT_TRUE(e.stopped.empty());
  const SofteningLaw truth = sample_parameters(kFitted, covariance(), 1, 99)[0];
  dem::Scene t = s;
  t.seed = 1000;
  t.k0 = truth.k0;
  t.gamma_k = truth.gamma_k;
  const dem::RunResult run = dem::run_oedometer(t, dem::RunOptions{});
  ASSERT_TRUE(run.complete) << run.stop_message;
  MeasuredCurve m;
  m.file = "synthetic";
  for (std::size_t i = 1; i < run.curve.size(); ++i) {
    m.x.push_back(run.curve[i].x);
    m.dh_h0.push_back(run.curve[i].dh_h0);
    m.line.push_back(static_cast<long>(i + 1));
  }
  CompareOptions co;
  co.x_max = s.x_max;
  const BandComparison honest = compare_with_band(m, e.band, co);
  EXPECT_GE(honest.inside_fraction, 0.8) << "inside " << honest.inside_fraction;
  const double shift = 3.0 * (e.band.hi.back() - e.band.mean.back());
  for (double& y : m.dh_h0) y += shift;
  const BandComparison shifted = compare_with_band(m, e.band, co);
  EXPECT_LE(shifted.inside_fraction, 0.2) << "inside " << shifted.inside_fraction;
  for (const auto& p : shifted.points) EXPECT_EQ(p.inside, std::abs(p.measured - p.mean) <= p.hi - p.mean);
}

TEST(PredictEnsemble, RefusesTooFewStoredPackings) {
  std::vector<dem::Packing> stored(2);
  EnsembleOptions o;
  o.members = 3;
  o.packings = &stored;
  EXPECT_THROW(predict_ensemble(small_scene(), kFitted, covariance(), o), InputError);
}

}  // namespace
}  // namespace swelldem
