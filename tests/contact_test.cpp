// Tests of fit/contact.hpp and fit/test_curve.hpp: contact, tare and noise from
// records shaped as a testing machine writes them, negative forces, breaks.
#include "swelldem/fit/contact.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "swelldem/error.hpp"
#include "swelldem/fit/compression.hpp"
#include "swelldem/fit/stiffness_fit.hpp"
#include "swelldem/fit/synthetic.hpp"
#include "support/machine_records.hpp"

namespace swelldem::fit {
namespace {

// 50 tests at 5 water contents (eq. 2, k0 = 4.29e8, gamma_k = 12), each
// recorded from 5-20 um above the particle, with a tare within +-2 mN and
// 1 mN of load-cell noise, negative readings kept.
SyntheticOptions machine_records() {
  SyntheticOptions o;
  o.breaks = 0;
  return test::as_machine_records(o);
}

TEST(Contact, MachineRecordsGiveTheTruthWithinTheIntervals) {
  const SyntheticOptions o = machine_records();
  const auto tests = synthesize_compression(o);
  ASSERT_EQ(tests.size(), 50u);
  std::size_t negative = 0;
  for (const auto& t : tests)
    for (double f : t.force) negative += f < 0.0 ? 1 : 0;
  EXPECT_GT(negative, 0u);  // the records hold negative readings: they are data
  const CompressionData data = make_compression_data(tests, {});
  const FitResult r = fit_stiffness(data, FitOptions{});
  EXPECT_LE(r.parameters.k0.ci_low, o.k0);
  EXPECT_GE(r.parameters.k0.ci_high, o.k0);
  EXPECT_LE(r.parameters.gamma_k.ci_low, o.gamma_k);
  EXPECT_GE(r.parameters.gamma_k.ci_high, o.gamma_k);
  EXPECT_FALSE(r.lack_of_fit.rejected);
  std::vector<double> noise;
  for (std::size_t i = 0; i < data.tests.size(); ++i) {
    EXPECT_TRUE(data.tests[i].contact.found) << data.tests[i].id;
    EXPECT_FALSE(data.tests[i].contact.toe_flag) << data.tests[i].id;
    // no test flagged for its seating (the old reader's "brittle" R2) or its toe; an outlier of the
    // per-test scatter (25 % at the driest water content) may be
    EXPECT_GE(data.tests[i].r2, FitOptions{}.min_r2) << data.tests[i].id;
    EXPECT_FALSE(data.tests[i].brittle_break.found) << data.tests[i].id;
    EXPECT_EQ(r.tests[i].reason.find("toe"), std::string::npos) << data.tests[i].id << ": " << r.tests[i].reason;
    noise.push_back(data.tests[i].contact.noise);
  }
  // from 10-40 readings in air each: a robust sd of so few readings scatters by ~30 %
  std::sort(noise.begin(), noise.end());
  EXPECT_NEAR(noise[noise.size() / 2], 1e-3, 0.15e-3);
  EXPECT_GT(noise.front(), 0.4e-3);
  EXPECT_LT(noise.back(), 2.5e-3);
}

// The contacts, against the seating travel drawn by the generator: rebuilt
// here from the same stream (the generator's draw order: the brittle choice
// (none), then per test diameter, factor, seating, tare, then the noise).
TEST(Contact, DetectedContactsWithinOneMicrometreOfTheTruth) {
  SyntheticOptions o = machine_records();
  const auto tests = synthesize_compression(o);
  const CompressionData data = make_compression_data(tests, {});
  // The truth from the records themselves: the first reading whose noise-free
  // force would be positive is the first after the seating; the generator
  // lays readings at 0, step, 2 step, ... through the seating, then the path
  // from contact, so the seating is where the grid restarts.
  for (const auto& t : data.tests) {
    const auto& d = t.raw_displacement;
    double seating = -1;
    for (std::size_t j = 1; j < d.size(); ++j)
      if (std::abs((d[j] - d[j - 1]) - o.displacement_step) > 1e-12) {  // the restart: a shorter step
        seating = d[j];
        break;
      }
    ASSERT_GE(seating, 0.0) << t.id;
    EXPECT_NEAR(t.contact.displacement, seating, 1e-6) << t.id;
  }
}

TEST(Contact, AFileThatStartsAtContactIsReadAsWritten) {
  SyntheticOptions o;  // the shipped design: starts at contact, forces clipped at 0
  const auto tests = synthesize_compression(o);
  CompressionOptions off;
  off.contact.rule = ContactRule::off;
  off.contact.end_at_break = false;
  CompressionOptions keep;
  keep.contact.end_at_break = false;
  const CompressionData a = make_compression_data(tests, keep), b = make_compression_data(tests, off);
  ASSERT_EQ(a.tests.size(), b.tests.size());
  for (std::size_t i = 0; i < a.tests.size(); ++i) {
    EXPECT_FALSE(a.tests[i].contact.found);
    EXPECT_EQ(a.tests[i].stiffness, b.tests[i].stiffness);  // exactly: nothing subtracted
    EXPECT_EQ(a.tests[i].displacement, b.tests[i].displacement);
  }
}

TEST(Contact, BreaksEndTheWindowAndAreFlaggedByTheDrop) {
  SyntheticOptions o;  // 3 brittle tests (drops to 35-60 %)
  const auto broken = synthetic_broken_ids(o);
  CompressionOptions end;
  end.contact.end_at_break = true;
  const CompressionData data = make_compression_data(synthesize_compression(o), end);
  const CompressionData kept = make_compression_data(synthesize_compression(o), {});
  for (std::size_t i = 0; i < data.tests.size(); ++i)  // found either way; by default the window runs on
    EXPECT_EQ(kept.tests[i].brittle_break.found, data.tests[i].brittle_break.found);
  for (const auto& t : data.tests) {
    const bool is_broken = std::find(broken.begin(), broken.end(), t.id) != broken.end();
    EXPECT_EQ(t.brittle_break.found, is_broken) << t.id;
    if (!is_broken) continue;
    EXPECT_GE(t.brittle_break.displacement, o.break_min - 1e-6) << t.id;
    EXPECT_LE(t.brittle_break.displacement, o.break_max) << t.id;
    for (double d : t.displacement) EXPECT_LE(d, t.brittle_break.displacement) << t.id;
    EXPECT_GT(t.r2, 0.99) << t.id;  // the window holds the elastic part only
  }
}

// A record of one test: 10 readings in air at a 0.25 mN tare with ~1.2 mN of
// noise (half of them below zero), then a linear rise of 40 mN/um from 9 um;
// `force` replaces the force of reading j_replaced.
std::string record(int j_replaced, const std::string& force) {
  std::string s = "test_id,w_percent,diameter_um,displacement_um,force_mN\n";
  const double air[10] = {0.3, -1.1, 1.2, -0.4, 0.9, -1.5, 0.2, 1.4, -0.8, 0.6};
  for (int j = 0; j < 40; ++j) {
    const double f = j < 10 ? air[j] : 0.25 + 40.0 * (j - 9);
    s += "t1,5,700,";
    s += std::to_string(j) + ",";
    s += j == j_replaced ? force : std::to_string(f);
    s += "\n";
  }
  return s;
}

// The same record with its air readings shifted above zero.
std::string all_positive() {
  std::string s = record(-1, ""), out;
  for (const char* neg : {"-1.1", "-0.4", "-1.5", "-0.8"}) {
    const auto at = s.find(std::string(",") + neg);
    s.replace(at + 1, std::string(neg).size(), std::string(neg).substr(1));
  }
  return s;
}

TEST(Contact, NegativeWithinTheNoiseIsDataBeyondItIsRefusedAtItsCell) {
  // below zero, but within 5 sd of the tare: a reading like the others
  EXPECT_NO_THROW(parse_compression_csv(record(3, "-2.0"), "rec.csv", {}));
  try {
    parse_compression_csv(record(5, "-40"), "rec.csv", {});
    FAIL() << "a force 40 mN below zero with a 0.25 mN tare and 1.2 mN of noise was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "rec.csv");
    EXPECT_EQ(e.where().line, 7);    // the names row is line 1, reading 5 is line 7
    EXPECT_EQ(e.where().column, 5);  // force_mN
    EXPECT_NE(std::string(e.what()).find("negative beyond the noise"), std::string::npos) << e.what();
  }
}

TEST(Contact, ACurveThatNeverLeavesTheNoiseIsRefused) {
  std::string s = "test_id,w_percent,diameter_um,displacement_um,force_mN\n";
  const double air[10] = {1.2, 1.7, 1.5, 1.9, 1.3, 1.6, 1.4, 1.8, 1.5, 1.1};
  for (int j = 0; j < 30; ++j) s += "t1,5,700," + std::to_string(j) + "," + std::to_string(air[j % 10]) + "\n";
  try {
    parse_compression_csv(s, "air.csv", {});
    FAIL() << "a test in air throughout was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "air.csv");
    EXPECT_EQ(e.where().line, 2);
    EXPECT_EQ(e.where().column, 5);
    EXPECT_NE(std::string(e.what()).find("never rises out of the load cell's noise"), std::string::npos) << e.what();
  }
}

TEST(Contact, NegativeForceWithoutReadingsBeforeContactIsRefused) {
  std::string s = "test_id,w_percent,diameter_um,displacement_um,force_N\nt1,5,700,0,0\nt1,5,700,1,-0.05\n";
  for (int j = 2; j < 8; ++j) s += "t1,5,700," + std::to_string(j) + "," + std::to_string(0.4 * (j - 1)) + "\n";
  try {
    parse_compression_csv(s, "clean.csv", {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 3);
    EXPECT_EQ(e.where().column, 5);
  }
}

TEST(Contact, OnsetRuleAndOffRule) {
  CompressionOptions onset, off;
  onset.contact.rule = ContactRule::onset;
  off.contact.rule = ContactRule::off;
  const auto toe = parse_compression_csv(record(-1, ""), "rec.csv", {});
  const auto on = parse_compression_csv(record(-1, ""), "rec.csv", onset);
  EXPECT_THROW(parse_compression_csv(record(-1, ""), "rec.csv", off), InputError);  // negative readings, no tare
  const auto none = parse_compression_csv(all_positive(), "rec.csv", off);
  // the rise starts at 9 um: toe compensation finds it, the onset rule keeps the last reading in the noise
  EXPECT_NEAR(toe.tests[0].contact.displacement, 9e-6, 1e-9);
  EXPECT_NEAR(toe.tests[0].contact.tare, 0.25e-3, 1e-12);
  EXPECT_NEAR(on.tests[0].contact.displacement, 9e-6, 1e-12);
  EXPECT_NEAR(toe.tests[0].apparent_stiffness, 40e-3 / 1e-6, 1e-3);  // 40 mN/um exactly after re-zeroing
  EXPECT_FALSE(none.tests[0].contact.found);
}

}  // namespace
}  // namespace swelldem::fit
