// Tests of what a posterior rests on (include/swelldem/infer/caveats.hpp) and of the warnings the
// report and the command make of it (report/infer_report.hpp: inference_warnings).
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "swelldem/infer/caveats.hpp"
#include "swelldem/report/infer_report.hpp"

namespace swelldem::infer {
namespace {

// A scatter from points that share m packings whose deviations are the same at every point.
PackingScatter shared_scatter(int m) {
  const int points = 6;
  Eigen::MatrixXd curves(points * m, 3);
  std::vector<int> group, packing;
  for (int i = 0; i < points; ++i)
    for (int j = 0; j < m; ++j) {
      curves.row(i * m + j) << 0.1 * i + 0.01 * j, 0.2 * i - 0.003 * j * j, 0.002 * (j % 3);
      group.push_back(i);
      packing.push_back(j);
    }
  return packing_scatter(curves, group, packing);
}

TEST(InferCaveats, FewPackingsIsTheirEffectiveDegreesOfFreedom) {
  const PackingScatter four = shared_scatter(4), twelve = shared_scatter(12);
  EXPECT_EQ(four.residual_dof, 18);  // many residuals ...
  EXPECT_NEAR(four.dof, 3.0, 1e-9);  // ... of three independent deviations
  EXPECT_TRUE(few_packings(four));
  EXPECT_NEAR(twelve.dof, 11.0, 1e-9);
  EXPECT_FALSE(few_packings(twelve));
}

// Samples of z evenly spread over [a, b] (quantiles known: a + q (b − a)).
Eigen::VectorXd spread(double a, double b, int n) { return Eigen::VectorXd::LinSpaced(n, a, b); }

// k0 (design box [2, 50] in value) sampled on ln 2 … ln 2 + 0.5: its lower edge; gamma_k
// (box [10, 30]) on 18 … 22: inside; tau (no design box: its prior [100, 1000] s) on ln 900 … ln 1000.
InferenceResult edge_case() {
  InferenceResult r;
  r.parameters.free = {make_prior("k0", Scale::log_uniform, 1.0, 100.0), make_prior("gamma_k", Scale::uniform, 0.0, 60.0),
                       make_prior("tau", Scale::log_uniform, 100.0, 1000.0)};
  r.stiffness_index = {0, 1};
  r.box_lo = Eigen::Vector2d(std::log(2.0), 10.0);
  r.box_hi = Eigen::Vector2d(std::log(50.0), 30.0);
  r.box_widen = 0.25;
  const int n = 2001;
  r.joint.z.resize(n, 3);
  r.joint.z.col(0) = spread(std::log(2.0), std::log(2.0) + 0.5, n);
  r.joint.z.col(1) = spread(18.0, 22.0, n);
  r.joint.z.col(2) = spread(std::log(900.0), std::log(1000.0), n);
  r.members = 4;
  return r;
}

TEST(InferCaveats, APosteriorOnABoundOfItsBoxIsFlagged) {
  const auto edges = box_edges(edge_case());
  ASSERT_EQ(edges.size(), 3u);
  EXPECT_EQ(edges[0].name, "k0");
  EXPECT_TRUE(edges[0].at_lo);
  EXPECT_FALSE(edges[0].at_hi);
  EXPECT_FALSE(edges[0].lo_is_prior);  // the design box's bound, inside the prior
  EXPECT_NEAR(edges[0].lo, 2.0, 1e-12);
  EXPECT_NEAR(edges[0].hi, 50.0, 1e-12);
  EXPECT_NEAR(edges[0].median, 2.0 * std::exp(0.25), 1e-9);
  EXPECT_FALSE(edges[1].at_edge());
  EXPECT_TRUE(edges[2].at_hi);
  EXPECT_FALSE(edges[2].at_lo);
  EXPECT_TRUE(edges[2].hi_is_prior);
}

TEST(InferCaveats, AnIntervalClearOfTheBoundByMoreThanTheFractionIsNot) {
  // k0's 2.5 % quantile is 0.0125 above ln 2 in z, 0.39 % of the box's width ln 25.
  InferenceResult r = edge_case();
  const double width = std::log(25.0), q = 0.025 * 0.5;
  EXPECT_TRUE(box_edges(r, 1.01 * q / width)[0].at_lo);
  EXPECT_FALSE(box_edges(r, 0.99 * q / width)[0].at_lo);
}

TEST(InferCaveats, TheWarningsNameTheCauseAndTheOptionThatHelps) {
  InferResult res;
  res.budget = 100;
  res.inference = edge_case();
  CurveReport few, many;
  few.label = "F = 5 N";
  few.scatter = shared_scatter(4);
  many.label = "F = 0.5 N";
  many.scatter = shared_scatter(12);
  res.inference.curves = {few, many};
  const auto w = report::inference_warnings(res);
  ASSERT_EQ(w.size(), 3u);
  EXPECT_NE(w[0].find("F = 5 N"), std::string::npos);
  EXPECT_NE(w[0].find("3 effective degrees of freedom"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("--members 8 with --budget 200"), std::string::npos) << w[0];
  EXPECT_EQ(w[0].find("0.5 N"), std::string::npos);
  EXPECT_EQ(w[1].rfind("k0: ", 0), 0u) << w[1];
  EXPECT_NE(w[1].find("lower edge of its design box"), std::string::npos) << w[1];
  EXPECT_NE(w[1].find("--box-widen 0.5"), std::string::npos) << w[1];
  EXPECT_EQ(w[2].rfind("tau: ", 0), 0u) << w[2];
  EXPECT_NE(w[2].find("upper edge of its prior range"), std::string::npos) << w[2];
  EXPECT_NE(w[2].find("prior's own"), std::string::npos) << w[2];
  EXPECT_EQ(w[2].find("--box-widen"), std::string::npos) << w[2];
  // Inside its box and on enough packings, nothing to say.
  res.inference.curves = {many};
  res.inference.joint.z.col(0) = spread(std::log(5.0), std::log(20.0), 2001);
  res.inference.joint.z.col(2) = spread(std::log(300.0), std::log(600.0), 2001);
  EXPECT_TRUE(report::inference_warnings(res).empty());
}

}  // namespace
}  // namespace swelldem::infer
