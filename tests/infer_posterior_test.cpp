// Tests of the posterior's parts (include/swelldem/infer/: prior, compression_likelihood,
// curve_likelihood, packing_scatter, sampler, posterior) against closed forms, and of the sampler
// against the exact posterior of the two-particle stand-in computed on a grid.
#include <cmath>
#include <numbers>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "swelldem/error.hpp"
#include "swelldem/infer/compression_likelihood.hpp"
#include "swelldem/infer/curve_likelihood.hpp"
#include "swelldem/infer/forward_model.hpp"
#include "swelldem/infer/packing_scatter.hpp"
#include "swelldem/infer/posterior.hpp"
#include "swelldem/infer/sampler.hpp"
#include "swelldem/random.hpp"

namespace swelldem::infer {
namespace {

TEST(InferPrior, CoordinatesAndRefusals) {
  const Prior b = make_prior("beta_k", Scale::log_uniform, 1e-3, 1.0);
  EXPECT_DOUBLE_EQ(b.z_lo(), std::log(1e-3));
  EXPECT_DOUBLE_EQ(b.z_hi(), 0.0);
  EXPECT_NEAR(b.from_z(b.to_z(0.05)), 0.05, 1e-15);
  EXPECT_THROW(make_prior("tau", Scale::log_uniform, 0.0, 1.0), InputError);
  EXPECT_THROW(make_prior("gamma_k", Scale::uniform, 2.0, 1.0), InputError);
  EXPECT_EQ(parse_parameter_list("tau,k0", "--params"), (std::vector<std::string>{"k0", "tau"}));
  EXPECT_EQ(parse_parameter_list("mu,beta_k", "--params"), (std::vector<std::string>{"beta_k", "mu"}));
  try {
    parse_parameter_list("k0,nonsense", "--params");
    FAIL() << "an unknown name was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "--params");
    EXPECT_NE(std::string(e.what()).find("nonsense"), std::string::npos);
  }
  EXPECT_THROW(parse_parameter_list("k0,k0", "--params"), InputError);
}

TEST(InferCompressionLikelihood, IsStudentTOfTheGroupMeans) {
  CompressionLikelihood l{{0.0, 0.1}, {1.0e8, 0.5e8}, {1.0e7, 0.2e7}, {10, 5}};
  const SofteningLaw law(1.1e8, 0.2, 10.0);
  const double t0 = (1.0e8 - 1.1e8) / 1.0e7;
  const double t1 = (0.5e8 - law.stiffness(0.1)) / 0.2e7;
  const double expected = -5.0 * std::log(1.0 + t0 * t0 / 9.0) - 2.5 * std::log(1.0 + t1 * t1 / 4.0);
  EXPECT_NEAR(l.log_density(law), expected, 1e-12);
}

fit::CompressionTest line_test(const std::string& id, double x, double slope) {
  fit::CompressionTest t;
  t.id = id;
  t.x = x;
  t.diameter = 1e-3;
  t.displacement = {5e-6, 10e-6, 15e-6};
  for (double d : t.displacement) t.force.push_back(slope * d);
  return t;
}

TEST(InferCompressionLikelihood, TakesTheGroupsOfTheDataAndRefusesAGroupWithoutScatter) {
  const auto data = fit::make_compression_data(
      {line_test("a", 0.05, 1.0e5), line_test("b", 0.05, 1.2e5), line_test("c", 0.1, 0.8e5), line_test("d", 0.1, 0.6e5)},
      {});
  const CompressionLikelihood l = compression_likelihood(data);
  ASSERT_EQ(l.x.size(), 2u);
  EXPECT_NEAR(l.mean[0], 1.1e8, 1e-3);
  EXPECT_NEAR(l.se[0], std::sqrt(2.0) * 1e7 / std::sqrt(2.0), 1e-3);
  const auto single = fit::make_compression_data(
      {line_test("a", 0.05, 1.0e5), line_test("b", 0.05, 1.2e5), line_test("c", 0.1, 0.8e5)}, {});
  EXPECT_THROW(compression_likelihood(single), InputError);
}

MeasuredCurve on_x(std::vector<double> x, std::vector<double> d) {
  MeasuredCurve m;
  m.x = std::move(x);
  m.dh_h0 = std::move(d);
  m.line.assign(m.x.size(), 0);
  return m;
}

TEST(InferCurveLikelihood, BetweenGridPointsIsABrownianBridgeOfTheIncrement) {
  const std::vector<double> grid = {0.0, 0.1, 0.2};
  const CurveLikelihood l(on_x({0.1}, {0.0}), grid, 0.5, 0.0);
  Eigen::Matrix3d cov;
  cov << 1.0, 0.5, 0.2, 0.5, 2.0, 0.4, 0.2, 0.4, 3.0;
  const double s0 = 1.0 + 2.0 - 2 * 0.5, s1 = 2.0 + 3.0 - 2 * 0.4;  // increments' variances
  const Eigen::MatrixXd b = l.between_grid_points({0.025, 0.075, 0.15, 0.1, 0.3}, cov);
  EXPECT_NEAR(b(0, 0), 0.25 * 0.75 * s0, 1e-12);
  EXPECT_NEAR(b(1, 1), 0.75 * 0.25 * s0, 1e-12);
  EXPECT_NEAR(b(0, 1), 0.25 * 0.25 * s0, 1e-12);  // min(a) (1 − max(a)) s²
  EXPECT_NEAR(b(1, 0), b(0, 1), 1e-15);
  EXPECT_NEAR(b(2, 2), 0.5 * 0.5 * s1, 1e-12);
  EXPECT_EQ(b(0, 2), 0.0);                         // another interval: another bridge
  EXPECT_EQ(b.row(3).norm() + b.row(4).norm(), 0.0);  // on a grid point, beyond the grid
}

TEST(InferCurveLikelihood, DiagonalCaseIsASumOfNormals) {
  const std::vector<double> grid = {0.0, 0.1, 0.2, 0.3};
  const CurveLikelihood l(on_x({0.1, 0.3}, {0.02, -0.01}), grid, 0.5, 0.003);
  CurvePrediction p{Eigen::Vector4d(0, 0.015, 0.0, 0.0), Eigen::Vector4d(0, 1e-4, 4e-4, 9e-4).asDiagonal()};
  auto normal = [](double r, double var) { return -0.5 * (r * r / var + std::log(2 * std::numbers::pi * var)); };
  const double floor2 = kNoiseFloor * kNoiseFloor, s2 = 0.003 * 0.003;
  const double expected = normal(0.02 - 0.015, 1e-4 + s2 + floor2) + normal(-0.01, 9e-4 + s2 + floor2);
  EXPECT_NEAR(l.log_density(p, 0.0), expected, 1e-10);
  // Halfway between grid points: weights 1/2, 1/2; beyond the grid: the last value.
  const Eigen::MatrixXd w = l.interpolation({0.15, 0.45});
  EXPECT_DOUBLE_EQ(w(0, 1), 0.5);
  EXPECT_DOUBLE_EQ(w(0, 2), 0.5);
  EXPECT_DOUBLE_EQ(w(1, 3), 1.0);
}

TEST(InferCurveLikelihood, MapsTimeWithEquation3) {
  MeasuredCurve m;
  m.has_time = true;
  m.time = {3600.0, 7200.0};
  m.dh_h0 = {0.0, 0.0};
  const CurveLikelihood l(m, {0.0, 0.25, 0.5}, 0.5, 0.0);
  const auto x = l.measured_x(3600.0);
  EXPECT_NEAR(x[0], 0.5 * (1 - std::exp(-1.0)), 1e-15);
  EXPECT_NEAR(x[1], 0.5 * (1 - std::exp(-2.0)), 1e-15);
}

TEST(InferPackingScatter, RecoversTheKnownCovarianceOfTheStandIn) {
  TwoParticleModel model(0.008, 0.005, 0.495, 20);
  std::vector<ForwardRun> runs;
  std::vector<int> group, packing;
  for (int g = 0; g < 40; ++g)
    for (int j = 0; j < 6; ++j) {
      runs.push_back({SofteningLaw(1.0, 0.05, 8.0 + 0.1 * g), g * 6 + j, std::nullopt});
      group.push_back(g);
      packing.push_back(g * 6 + j);
    }
  const auto curves = model.curves(runs);
  Eigen::MatrixXd c(static_cast<Eigen::Index>(curves.size()), 21);
  for (std::size_t i = 0; i < curves.size(); ++i) c.row(static_cast<Eigen::Index>(i)) = curves[i]->transpose();
  const PackingScatter s = packing_scatter(c, group, packing);
  // Every point its own 6 packings: 240 independent residuals less 40 group means.
  EXPECT_EQ(s.residuals, 240);
  EXPECT_EQ(s.residual_dof, 200);
  EXPECT_EQ(s.packings, 240);
  EXPECT_NEAR(s.dof, 200.0, 1e-9);
  EXPECT_GE(s.shrinkage, 0.0);
  EXPECT_LE(s.shrinkage, 1.0);
  const Eigen::MatrixXd truth = model.scatter_covariance();
  // 200 degrees of freedom: the variances within a few times sqrt(2/200) ≈ 10 %.
  EXPECT_LT((s.covariance.diagonal() - truth.diagonal()).norm() / truth.diagonal().norm(), 0.3);
  EXPECT_LT((s.covariance - truth).norm() / truth.norm(), 0.3);
}

// Curves y_ij = μ_i(x) + δ_j(x) + ε_ij(x) of points i and packings j, as rows of a matrix: μ from
// eq. 6 at point i, δ_j the stand-in's deviation of packing j (the same at every point), ε_ij an
// independent one of sd `own` (the packing × parameter interaction). `skip`: a run left out.
struct SharedDesign {
  Eigen::MatrixXd curves;
  std::vector<int> group, packing;
};

SharedDesign shared_design(int points, int m, double own, int skip = -1) {
  TwoParticleModel model(0.008, 0.005, 0.495, 20);
  Rng rng(5);
  SharedDesign d;
  std::vector<Eigen::VectorXd> rows;
  for (int i = 0; i < points; ++i)
    for (int j = 0; j < m; ++j) {
      Eigen::VectorXd y = *model.curves({{SofteningLaw(1.0, 0.05, 8.0 + i), j, std::nullopt}})[0];
      for (Eigen::Index k = 0; k < y.size(); ++k) y[k] += own * rng.normal();
      if (i * m + j == skip) continue;
      rows.push_back(y);
      d.group.push_back(i);
      d.packing.push_back(j);
    }
  d.curves.resize(static_cast<Eigen::Index>(rows.size()), 21);
  for (std::size_t r = 0; r < rows.size(); ++r) d.curves.row(static_cast<Eigen::Index>(r)) = rows[r].transpose();
  return d;
}

TEST(InferPackingScatter, AWhollySharedPackingEffectIsMMinusOneDegreesOfFreedom) {
  // 9 points on the same 4 packings, each packing's deviation the same at every point: the 36
  // residuals less 9 means are 27, but they hold 3 independent deviations (two-way fit exact).
  const SharedDesign d = shared_design(9, 4, 0.0);
  const PackingScatter s = packing_scatter(d.curves, d.group, d.packing);
  EXPECT_EQ(s.residuals, 36);
  EXPECT_EQ(s.residual_dof, 27);
  EXPECT_EQ(s.packings, 4);
  EXPECT_EQ(s.shared_dof, 3);
  EXPECT_NEAR(s.shared_fraction, 1.0, 1e-12);
  EXPECT_NEAR(s.dof, 3.0, 1e-9);
  // A run stopped by a guard (point 2, packing 1) leaves the packings connected: still 3.
  const SharedDesign gap = shared_design(9, 4, 0.0, 2 * 4 + 1);
  const PackingScatter g = packing_scatter(gap.curves, gap.group, gap.packing);
  EXPECT_EQ(g.residuals, 35);
  EXPECT_EQ(g.residual_dof, 26);
  EXPECT_NEAR(g.dof, 3.0, 1e-9);
}

TEST(InferPackingScatter, APartlySharedEffectHasTheSatterthwaiteDegreesOfFreedomOfTheTwoWayAnova) {
  const int points = 9, m = 4;
  const SharedDesign d = shared_design(points, m, 0.004);
  const PackingScatter s = packing_scatter(d.curves, d.group, d.packing);
  // The balanced two-way analysis by hand: residuals from the point means, their packing means
  // d_j (the shared effect), SS_p = points · Σ_j |d_j|² on m − 1, SS_r the rest on (points − 1)(m − 1).
  Eigen::MatrixXd r = d.curves;
  for (int i = 0; i < points; ++i) {
    const Eigen::RowVectorXd mean = d.curves.middleRows(i * m, m).colwise().mean();
    for (int j = 0; j < m; ++j) r.row(i * m + j) -= mean;
  }
  double ss_p = 0, ss_r = 0;
  for (int j = 0; j < m; ++j) {
    Eigen::RowVectorXd dj = Eigen::RowVectorXd::Zero(r.cols());
    for (int i = 0; i < points; ++i) dj += r.row(i * m + j) / points;
    ss_p += points * dj.squaredNorm();
    for (int i = 0; i < points; ++i) ss_r += (r.row(i * m + j) - dj).squaredNorm();
  }
  const double nu_p = m - 1, nu_r = (points - 1) * (m - 1);
  const double nu = (ss_p + ss_r) * (ss_p + ss_r) / (ss_p * ss_p / nu_p + ss_r * ss_r / nu_r);
  EXPECT_EQ(s.shared_dof, 3);
  EXPECT_NEAR(s.shared_fraction, ss_p / (ss_p + ss_r), 1e-10);
  EXPECT_NEAR(s.dof, nu, 1e-9 * nu);
  EXPECT_GT(s.dof, 3.0);
  EXPECT_LT(s.dof, 27.0);
  // The pooled covariance is the same sum of squares over residuals − points, whatever its split.
  EXPECT_NEAR(s.covariance.diagonal().sum(), (ss_p + ss_r) / 27.0, 1e-12);
}

TEST(InferSampler, CorrelatedGaussianMomentsWithinMonteCarloError) {
  Eigen::Matrix2d cov;
  cov << 1.0, 0.8, 0.8, 2.0;
  const Eigen::Matrix2d prec = cov.inverse();
  const Eigen::Vector2d mu(1.0, -2.0);
  auto f = [&](const Eigen::VectorXd& z) { return -0.5 * (z - mu).dot(prec * (z - mu)); };
  SamplerOptions o;
  o.samples = 4000;
  const auto s = sample_posterior(f, Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1), o);
  for (int i = 0; i < 2; ++i) {
    const Eigen::VectorXd col = s.z.col(i);
    const double mean = col.mean(), sd = std::sqrt((col.array() - mean).square().sum() / (col.size() - 1.0));
    EXPECT_NEAR(mean, mu[i], 4.0 * std::sqrt(cov(i, i) / s.ess[static_cast<std::size_t>(i)]));
    EXPECT_NEAR(sd, std::sqrt(cov(i, i)), 4.0 * std::sqrt(cov(i, i) / (2.0 * s.ess[static_cast<std::size_t>(i)])));
    EXPECT_LT(s.rhat[static_cast<std::size_t>(i)], 1.02);
    EXPECT_GT(s.ess[static_cast<std::size_t>(i)], 500.0);
  }
  EXPECT_GT(s.acceptance, 0.2);
  EXPECT_LT(s.acceptance, 0.6);
}

TEST(InferSampler, RhatFlagsChainsThatDisagree) {
  Eigen::MatrixXd draws(1000, 2);
  Rng rng(3);
  for (Eigen::Index i = 0; i < 1000; ++i) {
    draws(i, 0) = rng.normal();
    draws(i, 1) = 3.0 + rng.normal();
  }
  EXPECT_GT(split_rhat(draws), 1.5);
  draws.col(1).array() -= 3.0;
  EXPECT_LT(split_rhat(draws), 1.01);
  EXPECT_NEAR(effective_sample_size(draws), 2000.0, 300.0);  // independent draws
}

// The stand-in's posterior of (beta_k, gamma_k) with k0 and the curve's x axis known: compression
// groups made from eq. 2 at the truth, one curve of a packing the model has never seen.
struct StandIn {
  SofteningLaw truth{1.0, 0.05, 12.0};
  TwoParticleModel model{0.008, 0.004, 0.495, 24};
  Posterior posterior;

  explicit StandIn(double noise_sd, bool with_compression) {
    posterior.parameters.free = {make_prior("beta_k", Scale::log_uniform, 1e-3, 1.0),
                                 make_prior("gamma_k", Scale::uniform, 0.0, 40.0)};
    posterior.parameters.k0 = truth.k0;
    if (with_compression) {
      CompressionLikelihood c;
      Rng rng(11);
      for (double x : {0.04, 0.08, 0.12, 0.16}) {
        c.x.push_back(x);
        c.se.push_back(0.02 * truth.stiffness(x));
        c.mean.push_back(truth.stiffness(x) * (1.0 + 0.02 * rng.normal()));
        c.count.push_back(10);
      }
      posterior.compression = c;
    }
    const Eigen::VectorXd sample = *model.curves({{truth, 999, std::nullopt}})[0];
    Rng rng(5);
    std::vector<double> d;
    for (Eigen::Index k = 0; k < sample.size(); ++k) d.push_back(sample[k] + noise_sd * rng.normal());
    const Eigen::MatrixXd scatter = model.scatter_covariance();
    posterior.curves.push_back(
        {CurveLikelihood(on_x(model.grid(), d), model.grid(), 0.5, noise_sd),
         [this, scatter](const ParameterValues& v) { return CurvePrediction{model.mean_curve(law_of(v)), scatter}; }});
  }
};

struct GridMoments {
  Eigen::Vector2d mean, sd;
};

// Moments of the density on an n × n grid over [lo, hi] (cell centres).
GridMoments grid_moments(const Posterior& p, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, int n,
                         Eigen::Vector2d* box_lo = nullptr, Eigen::Vector2d* box_hi = nullptr) {
  Eigen::MatrixXd lp(n, n);
  const Eigen::Vector2d h = (hi - lo) / n;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) lp(i, j) = p.log_density(Eigen::Vector2d(lo[0] + (i + 0.5) * h[0], lo[1] + (j + 0.5) * h[1]));
  const double top = lp.maxCoeff();
  Eigen::Vector2d s1 = Eigen::Vector2d::Zero(), s2 = Eigen::Vector2d::Zero();
  double w = 0;
  Eigen::Vector2d blo = hi, bhi = lo;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector2d z(lo[0] + (i + 0.5) * h[0], lo[1] + (j + 0.5) * h[1]);
      const double e = std::exp(lp(i, j) - top);
      w += e;
      s1 += e * z;
      s2 += e * z.cwiseProduct(z);
      if (lp(i, j) > top - 30) {
        blo = blo.cwiseMin(z - 2 * h);
        bhi = bhi.cwiseMax(z + 2 * h);
      }
    }
  if (box_lo) *box_lo = blo.cwiseMax(lo);
  if (box_hi) *box_hi = bhi.cwiseMin(hi);
  const Eigen::Vector2d mean = s1 / w;
  return {mean, (s2 / w - mean.cwiseProduct(mean)).cwiseSqrt()};
}

TEST(InferSampler, MatchesTheGridPosteriorOfTheTwoParticleStandIn) {
  const StandIn s(0.002, true);
  const Eigen::Vector2d lo = s.posterior.parameters.z_lo(), hi = s.posterior.parameters.z_hi();
  Eigen::Vector2d blo, bhi;
  grid_moments(s.posterior, lo, hi, 160, &blo, &bhi);      // where the mass is
  const GridMoments g = grid_moments(s.posterior, blo, bhi, 200);  // finely there
  SamplerOptions o;
  o.samples = 20000;
  const Eigen::Vector2d start(std::log(0.2), 10.0);
  const auto m = sample_posterior([&](const Eigen::VectorXd& z) { return s.posterior.log_density(z); }, start,
                                  Eigen::Vector2d(0.5, 2.0), o);
  for (int i = 0; i < 2; ++i) {
    const Eigen::VectorXd col = m.z.col(i);
    const double mean = col.mean(), sd = std::sqrt((col.array() - mean).square().sum() / (col.size() - 1.0));
    const double ess = m.ess[static_cast<std::size_t>(i)];
    EXPECT_NEAR(mean, g.mean[i], 4.0 * g.sd[i] / std::sqrt(ess)) << "parameter " << i;
    EXPECT_NEAR(sd, g.sd[i], 4.0 * g.sd[i] / std::sqrt(2.0 * ess)) << "parameter " << i;
    EXPECT_LT(m.rhat[static_cast<std::size_t>(i)], 1.05);
  }
  // The data inform both: the posterior is far narrower than the prior.
  EXPECT_LT(g.sd[1], 0.1 * 40.0 / std::sqrt(12.0));
}

TEST(InferSampler, AnUninformativeCurveLeavesBetaAtItsPrior) {
  const StandIn s(1e3, false);  // a noise of 1000 in dh/h0: the curve says nothing
  SamplerOptions o;
  o.samples = 5000;
  const auto m = sample_posterior([&](const Eigen::VectorXd& z) { return s.posterior.log_density(z); },
                                  Eigen::Vector2d(std::log(0.05), 12.0), Eigen::Vector2d(1.0, 5.0), o);
  const Eigen::VectorXd col = m.z.col(0);
  const double lo = std::log(1e-3), hi = 0.0;
  const double prior_sd = (hi - lo) / std::sqrt(12.0);
  const double mean = col.mean(), sd = std::sqrt((col.array() - mean).square().sum() / (col.size() - 1.0));
  EXPECT_NEAR(mean, 0.5 * (lo + hi), 4.0 * prior_sd / std::sqrt(m.ess[0]));
  EXPECT_NEAR(sd, prior_sd, 4.0 * prior_sd / std::sqrt(2.0 * m.ess[0]));
}

}  // namespace
}  // namespace swelldem::infer
