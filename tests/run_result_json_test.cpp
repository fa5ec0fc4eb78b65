// Tests for include/swelldem/dem/run_result_json.hpp: a run's result survives JSON and its byte
// form (MessagePack) bit for bit, NaN, infinities, -0 and subnormals included; bad values are refused.
#include "swelldem/dem/run_result_json.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include <gtest/gtest.h>

#include "swelldem/distribute/distribute.hpp"
#include "swelldem/error.hpp"

namespace swelldem::dem {
namespace {

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// Every field set to a value no other field has, doubles that text would round.
RunResult sample() {
  RunResult r;
  r.h0 = 0.1 + 0.2;
  r.complete = true;
  r.stop_message = "step 12: particle 3 \"overlap\" é";
  r.stop_guard = Guard::thrown_apart;
  r.stop_cause = Cause::swelling_rate;
  r.steps = 123456789012L;
  r.swelling_steps = 2;
  r.deposition_steps = 3;
  r.loading_steps = 4;
  r.packing_reloaded = true;
  r.wall_s = 1.0 / 3.0;
  r.particle_steps_per_s = 7e12;
  r.peak_dh_h0 = -0.0;
  r.peak_x = std::nextafter(0.5, 1.0);
  r.final_dh_h0 = std::numeric_limits<double>::denorm_min();
  r.final_x = std::numeric_limits<double>::max();
  r.plate_mass = std::numeric_limits<double>::infinity();
  r.tau = -std::numeric_limits<double>::infinity();
  r.dt_min = std::numeric_limits<double>::quiet_NaN();
  r.dt_max = 1.5;  // a float32 value: MessagePack stores it short, still exact
  r.neighbour_builds = -5;
  r.unconverged_increments = 6;
  for (int k = 0; k < 3; ++k)
    r.curve.push_back({k - 1L, k / 7.0, k / 9.0, 1e-3 * k, -k / 11.0, 1e-300 * k, k + 0.1, std::sqrt(k + 2.0), 4.0 + k});
  return r;
}

void expect_same_bits(const RunResult& a, const RunResult& b) {
  for (auto m : {&RunResult::h0, &RunResult::wall_s, &RunResult::particle_steps_per_s, &RunResult::peak_dh_h0,
                 &RunResult::peak_x, &RunResult::final_dh_h0, &RunResult::final_x, &RunResult::plate_mass,
                 &RunResult::tau, &RunResult::dt_min, &RunResult::dt_max})
    EXPECT_EQ(bits(a.*m), bits(b.*m));
  for (auto m : {&RunResult::steps, &RunResult::swelling_steps, &RunResult::deposition_steps, &RunResult::loading_steps,
                 &RunResult::neighbour_builds, &RunResult::unconverged_increments})
    EXPECT_EQ(a.*m, b.*m);
  EXPECT_EQ(a.complete, b.complete);
  EXPECT_EQ(a.packing_reloaded, b.packing_reloaded);
  EXPECT_EQ(a.stop_message, b.stop_message);
  EXPECT_EQ(a.stop_guard, b.stop_guard);
  EXPECT_EQ(a.stop_cause, b.stop_cause);
  ASSERT_EQ(a.curve.size(), b.curve.size());
  for (std::size_t k = 0; k < a.curve.size(); ++k) {
    EXPECT_EQ(a.curve[k].step, b.curve[k].step);
    for (auto m : {&CurvePoint::t, &CurvePoint::x, &CurvePoint::h, &CurvePoint::dh_h0, &CurvePoint::kinetic_energy,
                   &CurvePoint::unbalanced_force, &CurvePoint::max_overlap_ratio, &CurvePoint::coordination})
      EXPECT_EQ(bits(a.curve[k].*m), bits(b.curve[k].*m));
  }
}

TEST(RunResultJson, BytesRoundTripBitForBit) {
  const RunResult r = sample();
  const std::string bytes = distribute::to_bytes(run_result_to_json(r));
  expect_same_bits(r, run_result_from_json(distribute::from_bytes(bytes)));
  EXPECT_EQ(bits(r.peak_dh_h0), bits(-0.0));  // the sample holds what it claims
  EXPECT_TRUE(std::isnan(r.dt_min));
}

TEST(RunResultJson, EmptyCurveAndDefaults) {
  const RunResult r;
  expect_same_bits(r, run_result_from_json(distribute::from_bytes(distribute::to_bytes(run_result_to_json(r)))));
}

TEST(RunResultJson, RefusesMissingOrMistypedFields) {
  nlohmann::json j = run_result_to_json(sample());
  j.erase("tau");
  EXPECT_THROW(run_result_from_json(j), InputError);
  j = run_result_to_json(sample());
  j["steps"] = "many";
  EXPECT_THROW(run_result_from_json(j), InputError);
  j = run_result_to_json(sample());
  j["curve"]["x"].erase(0);  // one point short
  EXPECT_THROW(run_result_from_json(j), InputError);
}

}  // namespace
}  // namespace swelldem::dem
