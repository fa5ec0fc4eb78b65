// Tests of fit/synthetic.hpp: the synthetic compression-test generator.
#include "swelldem/fit/synthetic.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "swelldem/material.hpp"

namespace {

using namespace swelldem::fit;

TEST(Synthetic, ShapeOfTheAppendixDesign) {
  const SyntheticOptions o;
  const auto tests = synthesize_compression(o);
  ASSERT_EQ(tests.size(), 50u);
  for (const auto& t : tests) {
    EXPECT_GE(t.diameter, 625e-6);
    EXPECT_LE(t.diameter, 800e-6);
    ASSERT_EQ(t.displacement.size(), 31u);  // 0, 1, ..., 30 µm
    EXPECT_DOUBLE_EQ(t.displacement.front(), 0.0);
    EXPECT_NEAR(t.displacement.back(), 30e-6, 1e-18);
    for (double f : t.force) EXPECT_GE(f, 0.0);
  }
  const auto data = make_compression_data(tests, {});
  ASSERT_EQ(data.groups.size(), 5u);
  const double w[] = {4.05, 7.89, 9.80, 11.55, 18.1};
  for (std::size_t g = 0; g < 5; ++g) {
    EXPECT_NEAR(data.groups[g].x, w[g] / 100.0, 1e-15);
    EXPECT_EQ(data.groups[g].count, 10u);
  }
  // drier particles scatter more (relative)
  EXPECT_GT(data.groups.front().sd / data.groups.front().mean, data.groups.back().sd / data.groups.back().mean);
  EXPECT_EQ(synthetic_broken_ids(o).size(), 3u);
}

TEST(Synthetic, NoiseFreeTestsFollowEquationTwoExactly) {
  SyntheticOptions o;
  o.cv_dry = o.cv_wet = o.noise = 0.0;
  o.breaks = 0;
  o.quantize = false;
  const auto data = make_compression_data(synthesize_compression(o), {});
  const swelldem::SofteningLaw law(o.k0, o.beta_k, o.gamma_k);
  for (const auto& t : data.tests) {
    EXPECT_NEAR(t.stiffness, law.stiffness(t.x), 1e-12 * law.stiffness(t.x)) << t.id;
    EXPECT_NEAR(t.r2, 1.0, 1e-12);
  }
}

TEST(Synthetic, BrittleTestsDropInsideTheWindow) {
  const SyntheticOptions o;
  const auto tests = synthesize_compression(o);
  const auto data = make_compression_data(tests, {});
  for (const auto& id : synthetic_broken_ids(o)) {
    const auto it = std::find_if(data.tests.begin(), data.tests.end(), [&](const auto& t) { return t.id == id; });
    ASSERT_NE(it, data.tests.end()) << id;
    EXPECT_LT(it->r2, 0.9) << id;
    // in one of the two driest groups
    EXPECT_LE(it->group, 1u) << id;
    // the force falls at least once by more than a third between two points
    bool dropped = false;
    for (std::size_t j = 1; j < it->force.size(); ++j)
      if (it->displacement[j] <= 22e-6 && it->force[j] < 0.67 * it->force[j - 1]) dropped = true;
    EXPECT_TRUE(dropped) << id;
  }
}

TEST(Synthetic, DeterministicForASeedAndDifferentForAnother) {
  SyntheticOptions o;
  const auto a = compression_csv(synthesize_compression(o), CsvUnits::um_N_percent);
  const auto b = compression_csv(synthesize_compression(o), CsvUnits::um_N_percent);
  EXPECT_EQ(a, b);
  o.seed += 1;
  EXPECT_NE(a, compression_csv(synthesize_compression(o), CsvUnits::um_N_percent));
}

TEST(Synthetic, ShippedFileIsTheGeneratorsOutput) {
  // data/compression/synthetic_couscous.csv = `swelldem synth-compression --out ...` with the defaults
  const std::filesystem::path path = std::filesystem::path(SWELLDEM_SOURCE_DIR) / "data/compression/synthetic_couscous.csv";
  std::ifstream in(path, std::ios::binary);
  ASSERT_TRUE(in) << path;
  std::ostringstream buf;
  buf << in.rdbuf();
  EXPECT_EQ(buf.str(), compression_csv(synthesize_compression(SyntheticOptions{}), CsvUnits::um_N_percent));
}

TEST(Synthetic, CsvInBothUnitSystemsParsesToTheSameTests) {
  const auto tests = synthesize_compression(SyntheticOptions{});
  const auto a = parse_compression_csv(compression_csv(tests, CsvUnits::um_N_percent), "a", {});
  const auto b = parse_compression_csv(compression_csv(tests, CsvUnits::mm_mN_fraction), "b", {});
  ASSERT_EQ(a.tests.size(), b.tests.size());
  for (std::size_t i = 0; i < a.tests.size(); ++i) {
    EXPECT_EQ(a.tests[i].id, b.tests[i].id);
    EXPECT_NEAR(a.tests[i].stiffness, b.tests[i].stiffness, 1e-12 * a.tests[i].stiffness);
    EXPECT_NEAR(a.tests[i].stiffness, make_compression_data(tests, {}).tests[i].stiffness, 1e-12 * a.tests[i].stiffness);
  }
}

TEST(Synthetic, RefusesBadOptions) {
  SyntheticOptions o;
  o.tests_per_group = 0;
  EXPECT_THROW(synthesize_compression(o), swelldem::InputError);
  o = SyntheticOptions{};
  o.beta_k = 0.0;
  EXPECT_THROW(synthesize_compression(o), swelldem::InputError);
  o = SyntheticOptions{};
  o.x = {0.1, -0.1};
  EXPECT_THROW(synthesize_compression(o), swelldem::InputError);
}

}  // namespace
