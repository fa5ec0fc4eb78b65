// Tests of fit/stiffness_fit.hpp: the Ceres fit of eq. 2, its uncertainties and refusals.
#include "swelldem/fit/stiffness_fit.hpp"

#include <gtest/gtest.h>

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "swelldem/error.hpp"
#include "swelldem/fit/lack_of_fit.hpp"
#include "swelldem/fit/synthetic.hpp"

namespace {

using namespace swelldem::fit;
using swelldem::InputError;
using swelldem::NumericalError;

constexpr PerParameter<double> kTrue = {.k0 = 4.29e8, .beta_k = 0.01, .gamma_k = 12.0};

SyntheticOptions noise_free() {
  SyntheticOptions s;
  s.cv_dry = s.cv_wet = 0.0;
  s.noise = 0.0;
  s.breaks = 0;
  s.quantize = false;
  return s;
}

FitOptions all_free(FitMode mode) {
  FitOptions o;
  o.mode = mode;
  o.fixed = {.k0 = std::nullopt, .beta_k = std::nullopt, .gamma_k = std::nullopt};
  o.choose_beta = false;  // a parameter fixed later stays fixed
  return o;
}

// The paper's model as given: beta_k fixed at 0.01, no choice by the data.
FitOptions beta_fixed(FitMode mode = FitMode::two_stage) {
  FitOptions o;
  o.mode = mode;
  o.choose_beta = false;
  return o;
}

std::string what(const FitOptions& o) {
  return to_string(o.mode) + "/" + to_string(o.weights) + "/" + to_string(o.loss);
}

// ---- noise-free data: every mode recovers the truth ----------------------

TEST(StiffnessFit, NoiseFreeDataEveryModeRecoversTheTruth) {
  const auto data = make_compression_data(synthesize_compression(noise_free()), {});
  for (FitMode mode : {FitMode::two_stage, FitMode::global})
    for (Weights w : {Weights::standard_error, Weights::uniform})
      for (Loss loss : {Loss::none, Loss::huber, Loss::cauchy}) {
        if (mode == FitMode::global && w == Weights::uniform) continue;  // weights are a two-stage option
        for (int fixed_beta = 0; fixed_beta < 2; ++fixed_beta) {
          FitOptions o = all_free(mode);
          o.weights = w;
          o.loss = loss;
          if (fixed_beta) o.fixed.beta_k = kTrue.beta_k;
          const FitResult r = fit_stiffness(data, o);
          ASSERT_TRUE(r.solver.converged) << what(o);
          for (Parameter p : kParameters)
            EXPECT_NEAR(r.parameters[p].value, kTrue[p], 1e-6 * kTrue[p])
                << parameter_name(p) << " " << what(o) << " beta fixed " << fixed_beta;
          EXPECT_TRUE(r.flagged_tests.empty());
        }
      }
}

TEST(StiffnessFit, NoiseFreeWithOtherParametersFixed) {
  const auto data = make_compression_data(synthesize_compression(noise_free()), {});
  for (Parameter fix : kParameters) {
    FitOptions o = all_free(FitMode::two_stage);
    o.fixed[fix] = kTrue[fix];
    const FitResult r = fit_stiffness(data, o);
    for (Parameter p : kParameters)
      EXPECT_NEAR(r.parameters[p].value, kTrue[p], 1e-6 * kTrue[p]) << parameter_name(fix);
    // a fixed parameter has no uncertainty and no covariance
    EXPECT_TRUE(r.parameters[fix].fixed);
    EXPECT_EQ(r.parameters[fix].se, 0.0);
    for (Parameter p : kParameters) {
      EXPECT_EQ(r.covariance(index(fix), index(p)), 0.0);
      EXPECT_EQ(r.covariance(index(p), index(fix)), 0.0);
    }
  }
}

// ---- coverage of the reported 95 % intervals ------------------------------
// 1000 seeded replicates per case (binomial sd of a coverage ≈ 0.9 %), so a
// pass is not a lucky draw near the 90 % bound. Measured at these seeds:
// shipped design 92.2 % (k0) / 93.0 % (gamma_k); all free 91.7 / 93.5 / 93.8 %
// (two-stage; global within 0.1 %). Below 95 % because the weights are
// estimated from 10 tests per group; see FitResult in the header.

struct Coverage {
  int n = 0;
  PerParameter<int> hit{};
};

Coverage coverage(FitMode mode, bool beta_free, int replicates) {
  Coverage c;
  for (int rep = 0; rep < replicates; ++rep) {
    SyntheticOptions s;
    s.breaks = 0;
    s.seed = 7000 + static_cast<std::uint64_t>(rep);
    if (beta_free) s.x = {0.0, 0.1, 0.2, 0.3, 0.4, 0.5};  // water contents that identify beta_k
    const auto data = make_compression_data(synthesize_compression(s), {});
    FitOptions o = beta_fixed(mode);
    if (beta_free) o.fixed.beta_k.reset();
    const FitResult r = fit_stiffness(data, o);
    ++c.n;
    for (Parameter p : kParameters)
      if (r.parameters[p].ci_low <= kTrue[p] && kTrue[p] <= r.parameters[p].ci_high) ++c.hit[p];
  }
  return c;
}

void expect_coverage(const Coverage& c, bool beta_free, const std::string& label) {
  for (Parameter p : kParameters) {
    if (p == Parameter::beta_k && !beta_free) continue;  // fixed at the truth: no interval
    const double f = static_cast<double>(c.hit[p]) / c.n;
    EXPECT_GE(f, 0.90) << label << " " << parameter_name(p);
    EXPECT_LE(f, 0.99) << label << " " << parameter_name(p);
  }
}

TEST(StiffnessFitCoverage, TwoStageShippedDesignBetaFixed) {
  expect_coverage(coverage(FitMode::two_stage, false, 1000), false, "two-stage");
}
TEST(StiffnessFitCoverage, GlobalShippedDesignBetaFixed) {
  expect_coverage(coverage(FitMode::global, false, 1000), false, "global");
}
TEST(StiffnessFitCoverage, TwoStageAllThreeFree) {
  expect_coverage(coverage(FitMode::two_stage, true, 1000), true, "two-stage all free");
}
TEST(StiffnessFitCoverage, GlobalAllThreeFree) {
  expect_coverage(coverage(FitMode::global, true, 1000), true, "global all free");
}

// ---- robustness: 2 of 50 tests multiplied by 10 ---------------------------

CompressionData with_two_outliers() {
  SyntheticOptions s;
  s.breaks = 0;
  s.seed = 4242;
  auto tests = synthesize_compression(s);
  for (auto* t : {&tests[2], &tests[23]})  // w4.05_03 and w9.8_04
    for (double& f : t->force) f *= 10.0;
  return make_compression_data(tests, {});
}

bool within_2se(const FitResult& r, Parameter p) {
  return std::abs(r.parameters[p].value - kTrue[p]) <= 2.0 * r.parameters[p].se;
}

TEST(StiffnessFitRobust, RobustLossRecoversTheTruthAndFlagsTheOutliers) {
  const auto data = with_two_outliers();
  ASSERT_EQ(data.tests.size(), 50u);
  for (FitMode mode : {FitMode::two_stage, FitMode::global}) {
    for (Loss loss : {Loss::huber, Loss::cauchy}) {
      FitOptions o;
      o.mode = mode;
      o.loss = loss;
      const FitResult r = fit_stiffness(data, o);
      EXPECT_TRUE(within_2se(r, Parameter::k0)) << what(o) << " k0 = " << r.k0() << " ± " << r.parameters.k0.se;
      EXPECT_TRUE(within_2se(r, Parameter::gamma_k)) << what(o) << " gamma_k = " << r.gamma_k() << " ± " << r.parameters.gamma_k.se;
      // both outliers are flagged (a lognormal tail test may be flagged as well)
      for (const char* id : {"w4.05_03", "w9.8_04"})
        EXPECT_NE(std::find(r.flagged_tests.begin(), r.flagged_tests.end(), id), r.flagged_tests.end())
            << what(o) << " " << id;
      EXPECT_LE(r.flagged_tests.size(), 4u) << what(o);
      EXPECT_LT(r.tests[2].weight, 0.2) << what(o);
      EXPECT_LT(r.tests[23].weight, 0.2) << what(o);
    }
    // the plain fit is pulled away: k0 or gamma_k lies outside 2 of its own SE of the truth
    // (its SE is already inflated by the misfit the outliers cause) ...
    FitOptions plain;
    plain.mode = mode;
    const FitResult r = fit_stiffness(data, plain);
    EXPECT_FALSE(within_2se(r, Parameter::k0) && within_2se(r, Parameter::gamma_k))
        << to_string(mode) << " plain: k0 = " << r.k0() << " ± " << r.parameters.k0.se << ", gamma_k = "
        << r.gamma_k() << " ± " << r.parameters.gamma_k.se;
    // ... and both are off by more than 2 SE of the fit to the same data without the outliers
    SyntheticOptions s;
    s.breaks = 0;
    s.seed = 4242;
    const FitResult clean = fit_stiffness(make_compression_data(synthesize_compression(s), {}), plain);
    EXPECT_GT(std::abs(r.k0() - kTrue.k0), 2.0 * clean.parameters.k0.se) << to_string(mode);
    EXPECT_GT(std::abs(r.gamma_k() - kTrue.gamma_k), 2.0 * clean.parameters.gamma_k.se) << to_string(mode);
  }
}

TEST(StiffnessFitRobust, CleanDataRobustAndPlainAgreeWithinTheirErrors) {
  SyntheticOptions s;
  s.breaks = 0;
  s.seed = 4242;
  const auto data = make_compression_data(synthesize_compression(s), {});
  FitOptions plain, huber;
  huber.loss = Loss::huber;
  const auto a = fit_stiffness(data, plain), b = fit_stiffness(data, huber);
  EXPECT_NEAR(a.k0(), b.k0(), a.parameters.k0.se);
  EXPECT_NEAR(a.gamma_k(), b.gamma_k(), a.parameters.gamma_k.se);
}

// ---- units: µm/N/percent and mm/mN/fraction give the same fit -------------

TEST(StiffnessFit, SameDataInOtherUnitsGiveTheSameFit) {
  const auto tests = synthesize_compression(SyntheticOptions{});
  const auto a = parse_compression_csv(compression_csv(tests, CsvUnits::um_N_percent), "a.csv", {});
  const auto b = parse_compression_csv(compression_csv(tests, CsvUnits::mm_mN_fraction), "b.csv", {});
  EXPECT_EQ(a.units.water, "w_percent");
  EXPECT_EQ(b.units.water, "x");
  EXPECT_EQ(b.units.force, "force_mN");
  for (FitMode mode : {FitMode::two_stage, FitMode::global}) {
    FitOptions o;
    o.mode = mode;
    const auto ra = fit_stiffness(a, o), rb = fit_stiffness(b, o);
    // the same decimal numbers, converted by different powers of ten: equal to rounding
    for (Parameter p : kParameters) {
      EXPECT_NEAR(ra.parameters[p].value, rb.parameters[p].value, 1e-9 * std::abs(ra.parameters[p].value));
      EXPECT_NEAR(ra.parameters[p].se, rb.parameters[p].se, 1e-7 * std::abs(ra.parameters[p].se) + 1e-300);
    }
    EXPECT_EQ(ra.flagged_tests, rb.flagged_tests);
  }
}

// ---- refusals: under-determined, unidentifiable, bounds --------------------

TEST(StiffnessFitRefuses, FewerWaterContentsThanFreeParametersNamesTheColumn) {
  std::string s = "test_id,diameter_um,w_percent,displacement_um,force_N\n";
  const char* ids[] = {"a", "b", "c", "d"};
  const double w[] = {5, 5, 10, 10}, f[] = {1.0, 1.1, 0.5, 0.55};
  for (int t = 0; t < 4; ++t)
    for (int j = 1; j <= 5; ++j)
      s += std::string(ids[t]) + ",700," + std::to_string(w[t]) + "," + std::to_string(j * 5.0) + "," +
           std::to_string(f[t] * j) + "\n";
  const auto data = parse_compression_csv(s, "two.csv", {});
  try {
    fit_stiffness(data, all_free(FitMode::two_stage));
    FAIL();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("two.csv:1:3"), std::string::npos) << m;
    EXPECT_NE(m.find("w_percent"), std::string::npos) << m;
    EXPECT_NE(m.find("2 distinct water contents but 3 free parameters"), std::string::npos) << m;
  }
  // with beta_k fixed (the default) two water contents determine k0 and gamma_k
  const FitResult r = fit_stiffness(data, FitOptions{});
  EXPECT_TRUE(r.solver.converged);
  EXPECT_FALSE(r.covariance_scaled);  // G = p: no scale to estimate
}

TEST(StiffnessFitRefuses, BetaAndGammaNotIdentifiedFromTheShippedRange) {
  // the shipped design stops at x = 0.181: with all three free the intervals leave the admissible range
  const auto data = make_compression_data(synthesize_compression(SyntheticOptions{}), {});
  try {
    fit_stiffness(data, all_free(FitMode::two_stage));
    FAIL() << "all three parameters were reported as identified";
  } catch (const NumericalError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("beta_k"), std::string::npos) << m;
    EXPECT_NE(m.find("gamma_k"), std::string::npos) << m;
    EXPECT_NE(m.find("cannot"), std::string::npos) << m;
    EXPECT_NE(m.find("--fix beta_k=0.01"), std::string::npos) << m;
    EXPECT_NE(m.find("0.181"), std::string::npos) << m;
  }
}

TEST(StiffnessFitRefuses, NoSofteningEndsOnTheBoundWithAnExplanation) {
  SyntheticOptions s = noise_free();
  s.beta_k = 1.0;  // k does not depend on x
  s.gamma_k = 0.0;
  s.cv_dry = s.cv_wet = 0.05;
  const auto data = make_compression_data(synthesize_compression(s), {});
  try {
    fit_stiffness(data, all_free(FitMode::two_stage));
    FAIL();
  } catch (const NumericalError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("no softening"), std::string::npos) << m;
  }
}

TEST(StiffnessFitRefuses, NoStartConvergingIsAClearError) {
  // One Ceres iteration is not enough from any start: the fit must stop with the cause, not
  // report the last iterate as a result. The same data converge with the default allowance.
  const auto data = make_compression_data(synthesize_compression(SyntheticOptions{}), {});
  for (FitMode mode : {FitMode::two_stage, FitMode::global}) {
    FitOptions o;
    o.mode = mode;
    EXPECT_TRUE(fit_stiffness(data, o).solver.converged) << to_string(mode);
    o.max_iterations = 1;
    try {
      fit_stiffness(data, o);
      FAIL() << to_string(mode) << ": a fit capped at one iteration was reported";
    } catch (const NumericalError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("did not converge"), std::string::npos) << m;
      EXPECT_NE(m.find("--max-iterations, now 1"), std::string::npos) << m;
    }
  }
  FitOptions bad;
  bad.max_iterations = 0;
  EXPECT_THROW(fit_stiffness(data, bad), InputError);
}

TEST(StiffnessFitRefuses, UniformWeightsWithoutDegreesOfFreedom) {
  SyntheticOptions s;
  s.x = {0.05, 0.10, 0.15};
  const auto data = make_compression_data(synthesize_compression(s), {});
  FitOptions o = all_free(FitMode::two_stage);
  o.weights = Weights::uniform;
  EXPECT_THROW(fit_stiffness(data, o), NumericalError);
}

TEST(StiffnessFitRefuses, FixedValuesOutsideTheBounds) {
  const auto data = make_compression_data(synthesize_compression(SyntheticOptions{}), {});
  FitOptions o;
  o.fixed.beta_k = 1.5;
  EXPECT_THROW(fit_stiffness(data, o), InputError);
  o.fixed.beta_k = 0.01;
  o.fixed.gamma_k = -1;
  EXPECT_THROW(fit_stiffness(data, o), InputError);
  o = beta_fixed();
  o.fixed = {.k0 = 1e8, .beta_k = 0.01, .gamma_k = 12.0};
  EXPECT_THROW(fit_stiffness(data, o), InputError);  // nothing left to fit
  o = FitOptions{};  // beta_k chosen by the data: an out-of-range fallback is refused before any fit
  o.fixed.beta_k = 0.0;
  EXPECT_THROW(fit_stiffness(data, o), InputError);
}

TEST(StiffnessFitRefuses, SingleTestGroupsNeedUniformWeights) {
  SyntheticOptions s;
  s.tests_per_group = 1;
  s.breaks = 0;
  const auto data = make_compression_data(synthesize_compression(s), {});
  EXPECT_THROW(fit_stiffness(data, FitOptions{}), InputError);
  FitOptions u;
  u.weights = Weights::uniform;
  EXPECT_NO_THROW(fit_stiffness(data, u));
}

// ---- results --------------------------------------------------------------

TEST(StiffnessFit, CovarianceIsSymmetricAndConsistentWithTheStandardErrors) {
  const auto data = make_compression_data(synthesize_compression(SyntheticOptions{}), {});
  for (FitMode mode : {FitMode::two_stage, FitMode::global}) {
    FitOptions o;
    o.mode = mode;
    const auto r = fit_stiffness(data, o);
    const int k0 = index(Parameter::k0), gamma_k = index(Parameter::gamma_k);
    EXPECT_NEAR(r.covariance(k0, gamma_k), r.covariance(gamma_k, k0), 1e-12 * std::abs(r.covariance(k0, gamma_k)));
    // standard errors and intervals against closed forms: covariance_test.cpp
    EXPECT_GT(r.correlation(k0, gamma_k), 0.5);  // k0 and gamma_k trade off: both raise the dry end
    EXPECT_LE(std::abs(r.correlation(k0, gamma_k)), 1.0);
    // intervals use t(G − p), G − p = 5 − 2 (Student t from Boost, not from the fit's own table)
    EXPECT_NEAR(r.parameters.k0.critical, boost::math::quantile(boost::math::students_t(3.0), 0.975), 1e-12);
    // the curve's standard error at a group reproduces the delta method by hand
    const double x = data.groups[2].x, e = std::exp(-r.gamma_k() * x);
    const double g0 = r.beta_k() + (1 - r.beta_k()) * e, g2 = -r.k0() * (1 - r.beta_k()) * x * e;
    const double var = g0 * g0 * r.covariance(k0, k0) + 2 * g0 * g2 * r.covariance(k0, gamma_k) +
                       g2 * g2 * r.covariance(gamma_k, gamma_k);
    EXPECT_NEAR(r.stiffness_se(x), std::sqrt(var), 1e-9 * std::sqrt(var));
    // the brittle tests of the shipped data are flagged by their R²
    for (const auto& id : synthetic_broken_ids(SyntheticOptions{}))
      EXPECT_NE(std::find(r.flagged_tests.begin(), r.flagged_tests.end(), id), r.flagged_tests.end()) << id;
  }
}

TEST(StiffnessFit, TwoStageAndGlobalAgreeOnTheShippedDesign) {
  // with 0.01 N noise against ~1–5 N forces the per-test scatter dominates:
  // the global fit is the two-stage fit up to a small fraction of an SE
  SyntheticOptions s;
  s.breaks = 0;
  const auto data = make_compression_data(synthesize_compression(s), {});
  FitOptions a, b;
  b.mode = FitMode::global;
  const auto ra = fit_stiffness(data, a), rb = fit_stiffness(data, b);
  EXPECT_NEAR(ra.k0(), rb.k0(), 0.05 * ra.parameters.k0.se);
  EXPECT_NEAR(ra.gamma_k(), rb.gamma_k(), 0.05 * ra.parameters.gamma_k.se);
  EXPECT_NEAR(rb.sigma_noise, s.noise, 0.2 * s.noise);
}

TEST(StiffnessFit, StudentQuantiles) {
  // two-sided 95 % points of Student's t (tables)
  EXPECT_NEAR(student_t95(1), 12.7062047, 1e-5);
  EXPECT_NEAR(student_t95(2), 4.30265273, 1e-6);
  EXPECT_NEAR(student_t95(3), 3.18244631, 1e-6);
  EXPECT_NEAR(student_t95(5), 2.57058184, 1e-6);
  EXPECT_NEAR(student_t95(10), 2.22813885, 1e-5);
  EXPECT_NEAR(student_t95(30), 2.04227246, 1e-5);
  EXPECT_NEAR(student_t95(1e9), 1.95996398, 1e-6);
  EXPECT_THROW(student_t95(0.5), InputError);
}

TEST(StiffnessFit, ParsesOptions) {
  EXPECT_EQ(parse_fix("beta_k=0.01"), std::make_pair(Parameter::beta_k, 0.01));
  EXPECT_EQ(parse_fix("k0=4.29e8"), std::make_pair(Parameter::k0, 4.29e8));
  EXPECT_THROW(parse_fix("beta=0.01"), InputError);
  EXPECT_THROW(parse_fix("gamma_k=twelve"), InputError);
  EXPECT_THROW(parse_fix("gamma_k"), InputError);
  EXPECT_EQ(parse_mode("global"), FitMode::global);
  EXPECT_THROW(parse_loss("l1"), InputError);
}


// ---- model choice: beta_k free when the data identify it ------------------

// The recipe of data/compression/synthetic_wide_range.csv (see data/README.md).
SyntheticOptions wide_range() {
  SyntheticOptions s;
  s.x = {0.01, 0.05, 0.10, 0.15, 0.20, 0.25, 0.30, 0.35, 0.40, 0.45};
  s.beta_k = 0.3;
  s.gamma_k = 15.0;
  s.seed = 20240612;
  return s;
}

bool holds(const ParameterEstimate& e, double truth) { return e.ci_low <= truth && truth <= e.ci_high; }

TEST(StiffnessFitModelChoice, WideRangeFreesBetaAndRecoversAllThree) {
  SyntheticOptions s = wide_range();
  s.breaks = 0;
  const auto data = make_compression_data(synthesize_compression(s), {});
  for (FitMode mode : {FitMode::two_stage, FitMode::global}) {
    FitOptions o;  // the default: beta_k chosen by the data
    o.mode = mode;
    const FitResult r = fit_stiffness(data, o);
    EXPECT_TRUE(r.beta_choice.by_data);
    EXPECT_TRUE(r.beta_choice.free) << r.beta_choice.reason;
    EXPECT_FALSE(r.parameters.beta_k.fixed);
    EXPECT_NE(r.beta_choice.reason.find("identify"), std::string::npos) << r.beta_choice.reason;
    EXPECT_TRUE(holds(r.parameters.k0, s.k0)) << to_string(mode) << " k0 " << r.k0();
    EXPECT_TRUE(holds(r.parameters.beta_k, s.beta_k)) << to_string(mode) << " beta_k " << r.beta_k();
    EXPECT_TRUE(holds(r.parameters.gamma_k, s.gamma_k)) << to_string(mode) << " gamma_k " << r.gamma_k();
    EXPECT_FALSE(r.lack_of_fit.rejected) << r.lack_of_fit.p_value;
    // the same as asking for beta_k free
    FitOptions f = o;
    f.fixed.beta_k.reset();
    EXPECT_EQ(fit_stiffness(data, f).beta_k(), r.beta_k());
  }
}

TEST(StiffnessFitModelChoice, NarrowRangeKeepsBetaFixedWithTheReasonAndTheSameAnswer) {
  const auto data = make_compression_data(synthesize_compression(SyntheticOptions{}), {});
  const FitResult chosen = fit_stiffness(data, FitOptions{});
  EXPECT_TRUE(chosen.beta_choice.by_data);
  EXPECT_FALSE(chosen.beta_choice.free);
  EXPECT_TRUE(chosen.parameters.beta_k.fixed);
  EXPECT_EQ(chosen.beta_k(), 0.01);
  const std::string& why = chosen.beta_choice.reason;
  EXPECT_NE(why.find("fixed at 0.01 (the paper's Table 1)"), std::string::npos) << why;
  EXPECT_NE(why.find("cannot all be identified"), std::string::npos) << why;
  // exactly the fit with beta_k fixed as asked
  const FitResult fixed = fit_stiffness(data, beta_fixed());
  EXPECT_FALSE(fixed.beta_choice.by_data);
  for (Parameter p : kParameters) {
    EXPECT_EQ(chosen.parameters[p].value, fixed.parameters[p].value) << parameter_name(p);
    EXPECT_EQ(chosen.parameters[p].se, fixed.parameters[p].se) << parameter_name(p);
  }
}

TEST(StiffnessFitModelChoice, DecisionIsTheFTestOfTheTwoFits) {
  // F = (Q_fixed − Q_free) / (Q_free / dof_free) on the group-level χ² of each fit, against F(1, dof_free)
  for (double beta : {0.01, 0.05, 0.3}) {
    SyntheticOptions s = wide_range();
    s.beta_k = beta;
    s.breaks = 0;
    const auto data = make_compression_data(synthesize_compression(s), {});
    FitOptions free = all_free(FitMode::two_stage);
    const FitResult a = fit_stiffness(data, beta_fixed()), b = fit_stiffness(data, free);
    const double qa = a.reduced_chi2 * a.dof, qb = b.reduced_chi2 * b.dof;
    const double f = (qa - qb) / (qb / b.dof);
    const double p = boost::math::cdf(boost::math::complement(boost::math::fisher_f_distribution<double>(1.0, b.dof), f));
    const FitResult r = fit_stiffness(data, FitOptions{});
    EXPECT_NEAR(r.beta_choice.p_value, p, 1e-12) << beta;
    EXPECT_EQ(r.beta_choice.free, p < 0.01) << beta << " p = " << p;
    EXPECT_EQ(r.beta_k(), p < 0.01 ? b.beta_k() : 0.01) << beta;
    EXPECT_NE(r.beta_choice.reason.find(p < 0.01 ? "reject beta_k = 0.01" : "do not reject it"), std::string::npos)
        << r.beta_choice.reason;
  }
}

TEST(StiffnessFitModelChoice, NoDegreeOfFreedomLeftKeepsBetaFixed) {
  // three water contents identify three parameters exactly and leave nothing to test eq. 2 with
  SyntheticOptions s = noise_free();
  s.x = {0.05, 0.2, 0.45};
  const FitResult r = fit_stiffness(make_compression_data(synthesize_compression(s), {}), FitOptions{});
  EXPECT_FALSE(r.beta_choice.free);
  EXPECT_NE(r.beta_choice.reason.find("no degree of freedom"), std::string::npos) << r.beta_choice.reason;
  EXPECT_TRUE(r.lack_of_fit.tested);  // with beta_k fixed one is left
}

// ---- lack of fit ----------------------------------------------------------

// k(x) with a sigmoidal drop at x = 0.15: not eq. 2.
SyntheticOptions sigmoidal() {
  SyntheticOptions s;
  s.x = {0.02, 0.06, 0.10, 0.14, 0.18, 0.22, 0.26, 0.30};
  s.cv_dry = s.cv_wet = 0.05;
  s.breaks = 0;
  s.seed = 31;
  s.stiffness = [](double x) { return 4.29e8 * (0.2 + 0.8 / (1.0 + std::exp((x - 0.15) / 0.02))); };
  return s;
}

TEST(StiffnessFitLackOfFit, SigmoidalLawIsRejected) {
  const auto data = make_compression_data(synthesize_compression(sigmoidal()), {});
  for (FitMode mode : {FitMode::two_stage, FitMode::global}) {
    FitOptions o;
    o.mode = mode;
    const FitResult r = fit_stiffness(data, o);  // a result: the rejection is information, not an error
    EXPECT_TRUE(r.lack_of_fit.tested);
    EXPECT_TRUE(r.lack_of_fit.rejected) << to_string(mode) << " p = " << r.lack_of_fit.p_value;
    EXPECT_TRUE(lack_of_fit_refused(r));  // callers stop ...
    FitResult accepted = r;
    accepted.options.accept_lack_of_fit = true;
    EXPECT_FALSE(lack_of_fit_refused(accepted));  // ... unless told to go on
    EXPECT_LT(r.lack_of_fit.p_value, 1e-6);
    EXPECT_EQ(r.lack_of_fit.level, 0.01);
    ASSERT_EQ(r.lack_of_fit.worst_groups.size(), 3u);
    const double z0 = std::abs(r.groups[r.lack_of_fit.worst_groups[0]].z);
    for (const auto& g : r.groups) EXPECT_LE(std::abs(g.z), z0);
  }
}

TEST(StiffnessFitLackOfFit, BetaFixedOnWideRangeDataIsRejectedAndFreeIsNot) {
  SyntheticOptions s = wide_range();
  s.breaks = 0;
  const auto data = make_compression_data(synthesize_compression(s), {});
  EXPECT_TRUE(fit_stiffness(data, beta_fixed()).lack_of_fit.rejected);
  EXPECT_FALSE(fit_stiffness(data, FitOptions{}).lack_of_fit.rejected);
  EXPECT_FALSE(lack_of_fit_refused(fit_stiffness(data, FitOptions{})));
}

TEST(StiffnessFitLackOfFit, StatisticIsTheSumOfNormalScoresOfTheGroupT) {
  // the definition, recomputed here: t_g = residual / SE with n_g − 1 dof → u_g of equal tail, Σ u² ~ χ²(G − p)
  const auto data = make_compression_data(synthesize_compression(SyntheticOptions{}), {});
  const FitResult r = fit_stiffness(data, beta_fixed());
  double sum = 0;
  for (std::size_t g = 0; g < data.groups.size(); ++g) {
    const double t = r.groups[g].residual / data.groups[g].se;
    const double tail = boost::math::cdf(
        boost::math::complement(boost::math::students_t_distribution<double>(data.groups[g].count - 1.0), std::abs(t)));
    const double u = boost::math::quantile(boost::math::complement(boost::math::normal_distribution<double>(), tail));
    sum += u * u;
  }
  EXPECT_NEAR(r.lack_of_fit.statistic, sum, 1e-9 * sum);
  EXPECT_EQ(r.lack_of_fit.dof, 3.0);
  const double p = boost::math::cdf(boost::math::complement(boost::math::chi_squared_distribution<double>(3.0), sum));
  EXPECT_NEAR(r.lack_of_fit.p_value, p, 1e-12);
  EXPECT_FALSE(r.lack_of_fit.rejected);  // the shipped design is eq. 2 data
  // as many groups as free parameters: nothing to test
  SyntheticOptions two;
  two.x = {0.05, 0.15};
  const FitResult r2 = fit_stiffness(make_compression_data(synthesize_compression(two), {}), beta_fixed());
  EXPECT_FALSE(r2.lack_of_fit.tested);
  EXPECT_FALSE(r2.lack_of_fit.rejected);
  EXPECT_TRUE(std::isnan(r2.lack_of_fit.p_value));
}

// ---- flags: against the test's own group ----------------------------------

TEST(StiffnessFitFlags, TwoTestsTimesTenInsideTheirGroupsAreFlagged) {
  SyntheticOptions s = wide_range();
  s.breaks = 0;
  auto tests = synthesize_compression(s);
  for (auto* t : {&tests[13], &tests[14]})  // w5_04 and w5_05: two in the same group
    for (double& f : t->force) f *= 10.0;
  const auto data = make_compression_data(tests, {});
  const FitResult r = fit_stiffness(data, FitOptions{});
  for (std::size_t i : {13u, 14u}) {
    EXPECT_TRUE(r.tests[i].flagged) << data.tests[i].id;
    EXPECT_GT(r.tests[i].z, 10.0) << data.tests[i].id;
    EXPECT_NE(r.tests[i].reason.find("against the other tests at its water content"), std::string::npos);
  }
}

TEST(StiffnessFitFlags, AGroupOffTheCurveFlagsNoneOfItsTests) {
  SyntheticOptions s = wide_range();
  s.breaks = 0;
  auto tests = synthesize_compression(s);
  const auto clean = make_compression_data(tests, {});
  for (auto& t : tests)
    if (std::abs(t.x - 0.20) < 1e-12)
      for (double& f : t.force) f *= 1.6;  // the whole group sits 60 % above eq. 2
  const auto shifted = make_compression_data(tests, {});
  FitOptions o = beta_fixed();  // and beta_k fixed: the curve misses the wet groups as well
  o.accept_lack_of_fit = true;
  const FitResult a = fit_stiffness(clean, o), b = fit_stiffness(shifted, o);
  EXPECT_TRUE(b.lack_of_fit.rejected);
  // a test's z depends on its group only: scaling a group scales its median and scatter alike
  EXPECT_EQ(a.flagged_tests, b.flagged_tests);
  for (std::size_t i = 0; i < tests.size(); ++i) EXPECT_NEAR(a.tests[i].z, b.tests[i].z, 1e-6) << tests[i].id;
  for (std::size_t i : shifted.groups[4].tests) EXPECT_FALSE(b.tests[i].flagged) << tests[i].id;
}

TEST(StiffnessFitFlags, ScaleIsQnOfTheGroup) {
  // stiffnesses 1..10 (× 1e8 N/m²) in one group: the 15th smallest of the 45 distances is 2 (nine 1s, eight 2s),
  // so Qn = 10/13.8 · 2.2219 · 2e8; the 10e8 test lies (10 − 5.5)/Qn from the median 5.5e8
  std::vector<CompressionTest> tests;
  for (int g = 0; g < 3; ++g)
    for (int i = 1; i <= 10; ++i) {
      CompressionTest t;
      t.id = std::to_string(g);
      t.id += '_';
      t.id += std::to_string(i);
      t.x = 0.05 * (g + 1);
      t.diameter = 700e-6;
      const double k = (g == 0 ? i : 11.0 - g) * 1e8;
      for (int j = 0; j <= 5; ++j) {
        t.displacement.push_back(j * 5e-6);
        t.force.push_back(k * t.diameter * j * 5e-6 * (g == 0 ? 1.0 : 1.0 + 0.01 * i));
        t.line.push_back(0);
      }
      tests.push_back(t);
    }
  const auto data = make_compression_data(tests, {});
  FitOptions o = beta_fixed();
  o.fixed.gamma_k = 5.0;  // only k0 free: these groups do not follow eq. 2
  o.accept_lack_of_fit = true;
  const FitResult r = fit_stiffness(data, o);
  const double qn = 10.0 / 13.8 * 2.2219 * 2e8;
  EXPECT_NEAR(r.groups[0].flag_scale, qn, 1e-6 * qn);
  EXPECT_NEAR(r.tests[9].z, (10e8 - 5.5e8) / qn, 1e-6);
}

// ---- brittle tests ----------------------------------------------------------

TEST(StiffnessFitBrittle, ExcludedTestsStayFlaggedAndTheFitIsThatOfTheOthers) {
  const auto tests = synthesize_compression(SyntheticOptions{});
  const auto data = make_compression_data(tests, {});
  FitOptions o = beta_fixed();
  o.brittle = Brittle::exclude;
  const FitResult r = fit_stiffness(data, o);
  EXPECT_EQ(r.n_brittle, 3u);
  EXPECT_EQ(r.n_excluded, 3u);
  std::vector<CompressionTest> kept;
  for (const auto& t : data.tests) {
    if (t.r2 >= o.min_r2) kept.push_back(t);
  }
  for (const auto& id : synthetic_broken_ids(SyntheticOptions{})) {
    const auto it = std::find_if(data.tests.begin(), data.tests.end(), [&](const auto& t) { return t.id == id; });
    const auto i = static_cast<std::size_t>(it - data.tests.begin());
    EXPECT_TRUE(r.tests[i].flagged && r.tests[i].excluded) << id;
    EXPECT_EQ(r.tests[i].weight, 0.0) << id;
  }
  EXPECT_EQ(r.groups[1].count, 7u);  // w = 7.89 % lost its three brittle tests
  const FitResult others = fit_stiffness(make_compression_data(kept, {}), beta_fixed());
  for (Parameter p : kParameters)
    EXPECT_NEAR(r.parameters[p].value, others.parameters[p].value, 1e-12 * std::abs(others.parameters[p].value));
  EXPECT_NEAR(r.parameters.k0.se, others.parameters.k0.se, 1e-9 * others.parameters.k0.se);
  EXPECT_EQ(r.n_points, others.n_points);
  // kept in (the default): the brittle tests pull k0 down, and the fit says so
  const FitResult in = fit_stiffness(data, beta_fixed());
  EXPECT_EQ(in.n_excluded, 0u);
  EXPECT_LT(in.k0(), r.k0());
  ASSERT_FALSE(in.warnings.empty());
  EXPECT_NE(in.warnings.back().find("--brittle exclude"), std::string::npos);
}

TEST(StiffnessFitBrittle, GlobalModeLeavesTheExcludedTestsOutOfTheProblem) {
  // The global problem has a random effect per used test only: an excluded test has no block to order.
  const auto data = make_compression_data(synthesize_compression(SyntheticOptions{}), {});
  FitOptions o = beta_fixed();
  o.mode = FitMode::global;
  o.brittle = Brittle::exclude;
  const FitResult r = fit_stiffness(data, o);
  EXPECT_TRUE(r.solver.converged);
  EXPECT_EQ(r.n_excluded, 3u);
  FitOptions kept = beta_fixed();
  kept.mode = FitMode::global;
  EXPECT_LT(fit_stiffness(data, kept).k0(), r.k0());  // the brittle tests pull k0 down in global mode too
}

}  // namespace
