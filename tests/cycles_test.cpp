// Tests of fit/cycles.hpp: cyclic compression tests split into branches and cycles.
#include "swelldem/fit/cycles.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "swelldem/fit/compression.hpp"
#include "swelldem/fit/stiffness_fit.hpp"
#include "swelldem/fit/synthetic.hpp"
#include "support/machine_records.hpp"

namespace swelldem::fit {
namespace {

// The paper's cyclic campaign: machine records (seating, tare, 1 mN noise),
// 7 cycles each loading 10 um further, a hold with 5 % relaxation, unloading to contact.
SyntheticOptions cyclic(double unloading_ratio) {
  SyntheticOptions o;
  o.breaks = 0;
  o.tests_per_group = 4;
  o.cycles = 7;
  o.cycle_step = 10e-6;
  o.unloading_ratio = unloading_ratio;
  o.cv_dry = o.cv_wet = 0.0;  // every test of a group has the law's stiffness: the truth per test
  return test::as_machine_records(o);
}

TEST(Cycles, SevenCyclesFoundWithTheirLoadingStiffnessWithinTwoPercent) {
  const SyntheticOptions o = cyclic(1.0);
  const SofteningLaw law(o.k0, o.beta_k, o.gamma_k);
  const CompressionData data = make_compression_data(synthesize_compression(o), {});
  for (const auto& t : data.tests) {
    ASSERT_EQ(t.cycles.size(), 7u) << t.id;
    const double truth = law.stiffness(t.x);  // N/m², k = k~ / (2r)
    for (std::size_t n = 0; n < t.cycles.size(); ++n) {
      const Cycle& c = t.cycles[n];
      EXPECT_NEAR(c.loading / truth, 1.0, 0.02) << t.id << " cycle " << n + 1;
      EXPECT_NEAR(c.unloading / truth, 1.0, 0.02) << t.id << " cycle " << n + 1;
      EXPECT_NEAR(c.relaxation_fraction, o.relaxation, 0.01) << t.id << " cycle " << n + 1;
      EXPECT_NEAR(c.peak_displacement, 10e-6 * static_cast<double>(n + 1), 1e-6) << t.id;
    }
    // the eq. 2 stiffness of a cyclic test is that of its first loading branch
    EXPECT_NEAR(t.stiffness / truth, 1.0, 0.02) << t.id;
  }
  EXPECT_EQ(data.cycles.tests, data.tests.size());
  EXPECT_EQ(data.cycles.cycles, 7u);
  EXPECT_TRUE(data.cycles.loading_constant);
  EXPECT_TRUE(data.cycles.unloading_constant);
  EXPECT_FALSE(data.cycles.unloading_differs);
}

TEST(Cycles, UnloadingStiffnessThatDiffersIsReportedAsSuch) {
  const SyntheticOptions o = cyclic(1.3);
  const CompressionData data = make_compression_data(synthesize_compression(o), {});
  EXPECT_TRUE(data.cycles.unloading_differs);
  EXPECT_NEAR(data.cycles.unloading_to_loading, 1.3, 0.03);
  EXPECT_TRUE(data.cycles.loading_constant);
}

TEST(Cycles, BranchesOfALoadHoldUnloadRecord) {
  const std::vector<double> d = {0, 1, 2, 3, 3, 3, 2, 1, 0, 1, 2};
  const auto b = split_branches(d);
  ASSERT_EQ(b.size(), 4u);
  EXPECT_EQ(b[0].kind, BranchKind::loading);
  EXPECT_EQ(b[0].end, 3u);
  EXPECT_EQ(b[1].kind, BranchKind::hold);
  EXPECT_EQ(b[2].kind, BranchKind::unloading);
  EXPECT_EQ(b[2].end, 8u);
  EXPECT_EQ(b[3].kind, BranchKind::loading);
  EXPECT_EQ(split_branches({0, 1, 2, 3}).size(), 1u);  // a test that only loads
}

TEST(Cycles, MeanOfTheCyclesIsOfferedForTheFit) {
  SyntheticOptions o = cyclic(1.0);
  CompressionOptions mean;
  mean.cyclic = CyclicStiffness::mean_loading;
  const CompressionData data = make_compression_data(synthesize_compression(o), mean);
  for (const auto& t : data.tests) {
    double s = 0;
    for (const auto& c : t.cycles) s += c.loading;
    EXPECT_DOUBLE_EQ(t.stiffness, s / 7.0) << t.id;
  }
}

}  // namespace
}  // namespace swelldem::fit
