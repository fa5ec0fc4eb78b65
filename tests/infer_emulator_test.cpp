// Tests of the design, the emulator and the inference algorithm (include/swelldem/infer/design.hpp,
// emulator.hpp, inference.hpp), with the two-particle stand-in (eq. 6) as the model.
#include <cmath>

#include <gtest/gtest.h>

#include "swelldem/error.hpp"
#include "swelldem/infer/design.hpp"
#include "swelldem/infer/emulator.hpp"
#include "swelldem/infer/inference.hpp"
#include "swelldem/infer/summary.hpp"
#include "swelldem/random.hpp"

namespace swelldem::infer {
namespace {

TEST(InferDesign, HaltonIsTheRadicalInverse) {
  EXPECT_DOUBLE_EQ(radical_inverse(1, 2), 0.5);
  EXPECT_DOUBLE_EQ(radical_inverse(3, 2), 0.75);
  EXPECT_DOUBLE_EQ(radical_inverse(6, 2), 0.375);
  EXPECT_NEAR(radical_inverse(5, 3), 7.0 / 9.0, 1e-15);
  const Eigen::MatrixXd z = halton_design(Eigen::Vector2d(0, -1), Eigen::Vector2d(2, 1), 2, 0);
  EXPECT_DOUBLE_EQ(z(0, 0), 1.0);
  EXPECT_NEAR(z(0, 1), -1.0 + 2.0 / 3.0, 1e-15);
  EXPECT_DOUBLE_EQ(z(1, 0), 0.5);
}

// z = (ln beta_k, gamma_k) → eq. 6 at k0 = 1.
Eigen::VectorXd stand_in_mean(const TwoParticleModel& m, const Eigen::VectorXd& z) {
  return m.mean_curve(SofteningLaw(1.0, std::exp(z[0]), z[1]));
}

TEST(InferEmulator, PredictsHeldOutCurvesOfTheStandIn) {
  const TwoParticleModel model(0.008, 0.004, 0.495, 24);
  const Eigen::Vector2d lo(std::log(0.03), 8.0), hi(std::log(0.3), 14.0);
  const Eigen::MatrixXd design = halton_design(lo, hi, 30);
  Eigen::MatrixXd means(30, 25);
  for (int i = 0; i < 30; ++i) means.row(i) = stand_in_mean(model, design.row(i).transpose()).transpose();
  const CurveEmulator em(design, means, std::vector<int>(30, 4), model.scatter_covariance(), lo, hi);
  EXPECT_GE(em.components(), 1);
  const Eigen::MatrixXd test = halton_design(lo, hi, 20, 500);
  double worst = 0, amplitude = 0, sum2 = 0;
  for (int i = 0; i < 20; ++i) {
    const Eigen::VectorXd truth = stand_in_mean(model, test.row(i).transpose());
    const CurvePrediction p = em.predict(test.row(i).transpose());
    worst = std::max(worst, (p.mean - truth).cwiseAbs().maxCoeff());
    sum2 += (p.mean - truth).squaredNorm();
    amplitude = std::max(amplitude, truth.cwiseAbs().maxCoeff());
  }
  // The design means are exact here, but the emulator takes them as means of 4 packings of sd 0.004:
  // it may smooth by about 0.002 (1 sd of such a mean), not by many times that.
  const double rms = std::sqrt(sum2 / (20.0 * 25.0));
  EXPECT_LT(rms, 0.004) << "amplitude " << amplitude;
  EXPECT_LT(worst, 0.02) << "amplitude " << amplitude;
  EXPECT_GT(amplitude, 0.05);
  const double loo = rms_difference(em.leave_one_out(), means);
  EXPECT_GT(loo, 0.0);
  EXPECT_LT(loo, 0.005);
}

// A curve of an unseen packing at the truth, compression groups from eq. 2 at the truth.
struct Case {
  SofteningLaw truth{1.0, 0.05, 12.0};
  TwoParticleModel model{0.008, 0.004, 0.495, 24};
  ParameterSet parameters;
  CompressionLikelihood compression;
  CurveInput curve;

  Case() {
    parameters.free = {make_prior("beta_k", Scale::log_uniform, 1e-3, 1.0),
                       make_prior("gamma_k", Scale::uniform, 0.0, 40.0)};
    parameters.k0 = 1.0;
    parameters.beta_k = 0.01;
    parameters.gamma_k = 10.0;
    Rng rng(11);
    for (double x : {0.04, 0.08, 0.12, 0.16}) {
      compression.x.push_back(x);
      compression.se.push_back(0.02 * truth.stiffness(x));
      compression.mean.push_back(truth.stiffness(x) * (1.0 + 0.02 * rng.normal()));
      compression.count.push_back(10);
    }
    const Eigen::VectorXd sample = *model.curves({{truth, 999, std::nullopt}})[0];
    curve.measured.x = model.grid();
    for (Eigen::Index k = 0; k < sample.size(); ++k) curve.measured.dh_h0.push_back(sample[k] + 0.002 * rng.normal());
    curve.measured.line.assign(curve.measured.x.size(), 0);
    curve.model = &model;
    curve.label = "stand-in";
  }
};

TEST(InferInference, TheStandInsTruthLiesInTheIntervalsWithinTheBudget) {
  Case c;
  InferenceOptions o;
  o.budget = 160;
  o.noise_sd = 0.002;
  o.sampler.samples = 3000;
  const InferenceResult r = run_inference(c.parameters, c.compression, {c.curve}, o);
  EXPECT_LE(r.model_runs, 160);
  EXPECT_EQ(r.model_runs, c.model.runs() - 1);  // the measurement is one run too
  ASSERT_EQ(r.curves.size(), 1u);
  ASSERT_EQ(r.curves[0].rounds.size(), 2u);
  EXPECT_TRUE(std::isfinite(r.curves[0].rounds[1].held_out_rms));
  EXPECT_LT(r.curves[0].rounds[1].held_out_rms, 0.01);
  // The stand-in's packing j deviates the same way at every point, and every point runs packings
  // 0 … 3: the scatter rests on 3 independent deviations, not on runs − points.
  const PackingScatter& s = r.curves[0].scatter;
  EXPECT_EQ(s.packings, 4);
  EXPECT_EQ(s.residual_dof, r.model_runs - static_cast<int>(r.curves[0].design.rows()));
  EXPECT_NEAR(s.dof, 3.0, 1e-9);
  const Eigen::Vector2d truth(std::log(0.05), 12.0);
  for (int i = 0; i < 2; ++i) {
    std::vector<double> v(r.joint.z.col(i).data(), r.joint.z.col(i).data() + r.joint.z.rows());
    std::sort(v.begin(), v.end());
    const double lo = v[v.size() / 40], hi = v[v.size() - 1 - v.size() / 40];
    EXPECT_LT(lo, truth[i]) << i;
    EXPECT_GT(hi, truth[i]) << i;
    EXPECT_LT(r.joint.rhat[static_cast<std::size_t>(i)], 1.1);
  }
  // The curve informs beta_k far beyond the compression tests: the joint interval is narrower.
  const auto width = [](const Eigen::VectorXd& col) { return col.maxCoeff() - col.minCoeff(); };
  EXPECT_LT(width(r.joint.z.col(0)), 0.5 * width(r.compression_only->z.col(0)));
}

TEST(InferInference, AFrictionTheModelIgnoresStaysAtItsPrior) {
  // eq. 6 has no friction: with mu inferred beside beta_k and gamma_k, the design, the emulator and
  // the sampler all see mu, and its posterior must be its prior, uniform on [0.1, 1]: mean 0.55,
  // sd 0.9/√12 = 0.26 (Monte Carlo error of 12 000 correlated draws: about 0.01).
  Case c;
  c.parameters.free.push_back(make_prior("mu", Scale::uniform, 0.1, 1.0));
  c.parameters.mu = 0.5;
  InferenceOptions o;
  o.budget = 160;
  o.noise_sd = 0.002;
  o.sampler.samples = 3000;
  const InferenceResult r = run_inference(c.parameters, c.compression, {c.curve}, o);
  ASSERT_EQ(r.stiffness_index.size(), 3u);  // the model's parameters: beta_k, gamma_k, mu
  const Eigen::VectorXd mu = r.joint.z.col(2);
  const double mean = mu.mean(), sd = std::sqrt((mu.array() - mean).square().mean());
  EXPECT_NEAR(mean, 0.55, 0.05);
  EXPECT_NEAR(sd, 0.9 / std::sqrt(12.0), 0.03);
  EXPECT_LT(mu.minCoeff(), 0.15);
  EXPECT_GT(mu.maxCoeff(), 0.95);
  EXPECT_FALSE(summarise(r.joint, r.parameters)[2].informed());
}

TEST(InferInference, RefusesABudgetBelowTheDesign) {
  Case c;
  InferenceOptions o;
  o.budget = 20;
  try {
    run_inference(c.parameters, c.compression, {c.curve}, o);
    FAIL() << "a budget of 20 was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "--budget");
  }
  EXPECT_EQ(c.model.runs(), 1);  // the measurement alone
}

}  // namespace
}  // namespace swelldem::infer
