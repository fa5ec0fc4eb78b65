// tests/support/stress_check.hpp — what a stability stress case must end with: the outcome
// documented for it. Either the run completes with a bounded curve whose case-specific properties
// hold (the case's own check), or it stops with the guard and the cause documented for it (the
// values a GuardStop carries, guards.hpp) and keeps a bounded curve up to the stop — never a
// hang, a crash, another guard or a silent garbage curve.
// Bound of every recorded point: -1 < dh/h0 < 2 [(1 + alpha_r x)^(2/3)] - 1 (a height can neither
// vanish nor grow more than twice as fast as the particles' cross-section), and overlaps at most
// overlap_guard. Shared by the `stress` set (CI) and the `stress_full` set (default particle count
// and 5000 particles, run by hand).
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "swelldem/dem/simulation.hpp"

namespace swelldem::test {

// The outcome documented for a stress case: complete (then `check` asserts the curve's
// properties), or a stop by `guard` naming `cause`.
struct Outcome {
  dem::Guard guard = dem::Guard::none;
  dem::Cause cause = dem::Cause::none;
  std::function<void(const dem::Scene&, const dem::RunResult&)> check;  // complete runs only
};
inline Outcome completes(std::function<void(const dem::Scene&, const dem::RunResult&)> check) {
  return {dem::Guard::none, dem::Cause::none, std::move(check)};
}
inline Outcome stops(dem::Guard guard, dem::Cause cause) { return {guard, cause, {}}; }

// Every recorded point finite and within the bound above.
inline void expect_bounded(const dem::Scene& s, const dem::RunResult& r) {
  for (const auto& p : r.curve) {
    ASSERT_TRUE(std::isfinite(p.dh_h0) && std::isfinite(p.h) && std::isfinite(p.kinetic_energy));
    EXPECT_GT(p.dh_h0, -1.0);
    EXPECT_LT(p.dh_h0, 2.0 * std::pow(1.0 + s.alpha_r * p.x, 2.0 / 3.0) - 1.0) << "x = " << p.x;
    EXPECT_LE(p.max_overlap_ratio, s.overlap_guard);
  }
}

// Also prints the outcome (ctest -V shows it): the final dh/h0 or the stop message.
inline void expect_outcome(const dem::Scene& s, const dem::RunResult& r, const Outcome& expected) {
  if (r.complete)
    std::cout << "outcome: complete, " << r.curve.size() << " points, final dh/h0 = " << r.curve.back().dh_h0
              << " at x = " << r.curve.back().x << "\n";
  else
    std::cout << "outcome: stopped after " << r.curve.size() << " points (" << dem::to_string(r.stop_guard) << ", "
              << dem::to_string(r.stop_cause) << "): " << r.stop_message << "\n";
  EXPECT_EQ(dem::to_string(r.stop_guard), dem::to_string(expected.guard)) << r.stop_message;
  EXPECT_EQ(dem::to_string(r.stop_cause), dem::to_string(expected.cause)) << r.stop_message;
  EXPECT_EQ(r.complete, expected.guard == dem::Guard::none);
  expect_bounded(s, r);
  if (r.complete) {
    EXPECT_EQ(r.curve.size(), static_cast<std::size_t>(s.curve_points) + 1);
    if (expected.check) expected.check(s, r);
  } else {
    EXPECT_NE(r.stop_message.find("step "), std::string::npos) << r.stop_message;
  }
}

// Runs s, then s with half the time-step factor and twice the steps (the same simulated time: x
// follows eq. 3 in the step count); the curves must agree to tol in dh/h0 at every point.
inline void expect_curve_kept_when_dt_halved(dem::Scene s, double tol) {
  const dem::RunResult a = dem::run_oedometer(s, dem::RunOptions{});
  s.dt_safety /= 2;
  s.steps *= 2;
  const dem::RunResult b = dem::run_oedometer(s, dem::RunOptions{});
  ASSERT_TRUE(a.complete && b.complete);
  ASSERT_EQ(a.curve.size(), b.curve.size());
  double worst = 0;
  for (std::size_t i = 0; i < a.curve.size(); ++i) {
    EXPECT_NEAR(a.curve[i].x, b.curve[i].x, 2e-3);
    EXPECT_NEAR(a.curve[i].dh_h0, b.curve[i].dh_h0, tol) << "x = " << a.curve[i].x;
    worst = std::max(worst, std::abs(a.curve[i].dh_h0 - b.curve[i].dh_h0));
  }
  std::cout << "outcome: largest change of dh/h0 when dt is halved: " << worst << " (bound " << tol << ")\n";
}

// The same over `seeds` packings (seeds 1..seeds): the seed means must agree to tol at every point.
// One packing's path is chaotic (docs/accuracy.md); its seed mean is what converges.
inline void expect_seed_mean_kept_when_dt_halved(dem::Scene s, int seeds, double tol) {
  std::vector<double> a, b;
  for (int k = 1; k <= seeds; ++k) {
    s.seed = static_cast<std::uint64_t>(k);
    dem::Scene half = s;
    half.dt_safety /= 2;
    half.steps *= 2;
    const dem::RunResult ra = dem::run_oedometer(s, dem::RunOptions{}), rb = dem::run_oedometer(half, dem::RunOptions{});
    ASSERT_TRUE(ra.complete && rb.complete) << ra.stop_message << rb.stop_message;
    ASSERT_EQ(ra.curve.size(), rb.curve.size());
    a.resize(ra.curve.size(), 0.0);
    b.resize(rb.curve.size(), 0.0);
    for (std::size_t i = 0; i < a.size(); ++i) {
      a[i] += ra.curve[i].dh_h0 / seeds;
      b[i] += rb.curve[i].dh_h0 / seeds;
    }
  }
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a[i], b[i], tol) << "point " << i;
    worst = std::max(worst, std::abs(a[i] - b[i]));
  }
  std::cout << "outcome: largest change of the " << seeds << "-seed mean of dh/h0 when dt is halved: " << worst
            << " (bound " << tol << ")\n";
}

}  // namespace swelldem::test
