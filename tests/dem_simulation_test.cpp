// run_oedometer on the default scene with a reduced particle count: the paper's Fig. 2 physics
// (F = 0.01 N dilates monotonically, roughly like the particle area; F = 5 N dilates then
// compacts), bitwise determinism, the guards firing with the documented messages, and the
// refusal of F <= 0.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "swelldem/dem/simulation.hpp"
#include "swelldem/report/run_report.hpp"
#include "swelldem/error.hpp"

namespace {
using namespace swelldem::dem;

Scene reduced(double force) {
  Scene s;  // the default scene (paper Table 1), 100 particles instead of 407 (about 4 layers)
  s.n_particles = 100;
  s.steps = 30000;
  s.curve_points = 30;
  s.force = force;
  return s;
}

// The quasi-static driver on 40 particles, 10 curve points.
Scene small_quasi_static(double force, double qs_tolerance) {
  Scene s = reduced(force);
  s.n_particles = 40;
  s.driver = Driver::quasi_static;
  s.curve_points = 10;
  s.qs_tolerance = qs_tolerance;
  return s;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(DemSimulation, SmallLoadDilatesMonotonically) {
  const RunResult r = run_oedometer(reduced(0.01), RunOptions{});
  ASSERT_TRUE(r.complete) << r.stop_message;
  ASSERT_EQ(r.curve.size(), 31u);
  EXPECT_EQ(r.curve.front().x, 0.0);
  EXPECT_EQ(r.curve.front().dh_h0, 0.0);
  EXPECT_GT(r.h0, 0.0);
  for (std::size_t i = 1; i < r.curve.size(); ++i) {
    EXPECT_GT(r.curve[i].x, r.curve[i - 1].x);
    EXPECT_GT(r.curve[i].dh_h0, r.curve[i - 1].dh_h0) << "x = " << r.curve[i].x;  // strictly rising
  }
  // Virtually free swelling at constant packing fraction: h ~ particle area ~ (1 + x)^(2/3).
  const double x = r.curve.back().x, guide = std::pow(1 + x, 2.0 / 3.0) - 1;
  EXPECT_NEAR(r.final_dh_h0 / guide, 1.0, 0.25) << r.final_dh_h0 << " vs " << guide;
  EXPECT_EQ(r.peak_x, x);
}

TEST(DemSimulation, LargeLoadDilatesThenCompacts) {
  const RunResult r = run_oedometer(reduced(5.0), RunOptions{});
  ASSERT_TRUE(r.complete) << r.stop_message;
  EXPECT_GT(r.peak_dh_h0, 0.005);                      // dilation first
  EXPECT_GT(r.peak_x, 0.02);
  EXPECT_LT(r.peak_x, 0.3);                            // peak well inside the run
  EXPECT_LT(r.final_dh_h0, r.peak_dh_h0 - 0.03);       // then compaction
  EXPECT_LT(r.final_dh_h0, 0.0);                       // below h0 at the end (paper Fig. 2, 5 N)
  // Rise to the peak, fall after it (allowing no reversal larger than 1e-3 on the way).
  for (const auto& p : r.curve) {
    if (p.x < r.peak_x) {
      EXPECT_LE(p.dh_h0, r.peak_dh_h0);
    }
  }
  double lowest = r.peak_dh_h0;
  for (const auto& p : r.curve)
    if (p.x > r.peak_x) {
      EXPECT_LT(p.dh_h0, lowest + 1e-3) << "x = " << p.x;
      lowest = std::min(lowest, p.dh_h0);
    }
  // Overlaps grow as the particles soften (about 19x in the contact stiffness's 2/3 power) but stay under the guard.
  EXPECT_GT(r.curve.back().max_overlap_ratio, 5 * r.curve.front().max_overlap_ratio);
  EXPECT_LT(r.curve.back().max_overlap_ratio, 0.9);
}

TEST(DemSimulation, SameSeedSameBits) {
  Scene s = reduced(0.5);
  s.n_particles = 40;
  s.steps = 5000;
  const std::string a = swelldem::report::curve_csv(run_oedometer(s, RunOptions{}));
  const std::string b = swelldem::report::curve_csv(run_oedometer(s, RunOptions{}));
  EXPECT_EQ(a, b);
  s.seed = 2;
  EXPECT_NE(swelldem::report::curve_csv(run_oedometer(s, RunOptions{})), a);
}

TEST(DemSimulation, ImpossibleLoadStopsWithTheOverlapGuard) {
  Scene s = reduced(200.0);
  s.n_particles = 40;
  s.steps = 5000;
  const RunResult r = run_oedometer(s, RunOptions{});
  ASSERT_FALSE(r.complete);
  EXPECT_TRUE(contains(r.stop_message, "step ")) << r.stop_message;
  EXPECT_TRUE(contains(r.stop_message, "particle ")) << r.stop_message;
  EXPECT_TRUE(contains(r.stop_message, "load too high for the softened stiffness")) << r.stop_message;
  EXPECT_EQ(r.stop_guard, Guard::overlap);
  EXPECT_EQ(r.stop_cause, Cause::load);
  for (const auto& p : r.curve) EXPECT_TRUE(std::isfinite(p.dh_h0));
}

TEST(DemSimulation, SofteningTooFarStopsDuringSwelling) {
  Scene s = reduced(5.0);
  s.n_particles = 40;
  s.steps = 5000;
  s.beta_k = 1e-4;  // the stiffness falls 10^4 times: overlaps would exceed the radius
  const RunResult r = run_oedometer(s, RunOptions{});
  ASSERT_FALSE(r.complete);
  EXPECT_TRUE(contains(r.stop_message, "swelling phase")) << r.stop_message;
  EXPECT_TRUE(contains(r.stop_message, "load too high for the softened stiffness")) << r.stop_message;
  EXPECT_EQ(r.stop_guard, Guard::overlap);
  EXPECT_EQ(r.stop_cause, Cause::load);
  ASSERT_GE(r.curve.size(), 2u);  // the curve up to the stop is kept
  EXPECT_GT(r.h0, 0.0);
}

TEST(DemSimulation, TooLargeTimeStepIsNamedAsTheCause) {
  Scene s = reduced(0.5);
  s.n_particles = 40;
  s.dt_safety = 5.0;
  const RunResult r = run_oedometer(s, RunOptions{});
  ASSERT_FALSE(r.complete);
  EXPECT_TRUE(contains(r.stop_message, "time step too large")) << r.stop_message;
  EXPECT_TRUE(contains(r.stop_message, "particle ")) << r.stop_message;
  EXPECT_EQ(r.stop_cause, Cause::time_step);
}

// Swelling far too fast for an almost free packing (F = 1e-4 N, x to 0.5 in 4000 steps): the
// growth throws the particles; the stop names the swelling rate as the cause, not the time step,
// and the same scene swelled slowly completes.
TEST(DemSimulation, SwellingTooFastIsNamedAsTheCause) {
  Scene s = reduced(1e-4);
  s.n_particles = 40;
  s.steps = 4000;
  const RunResult r = run_oedometer(s, RunOptions{});
  ASSERT_FALSE(r.complete);
  EXPECT_TRUE(contains(r.stop_message, "swelling phase")) << r.stop_message;
  EXPECT_TRUE(contains(r.stop_message, "swelling too fast for the load")) << r.stop_message;
  EXPECT_FALSE(contains(r.stop_message, "time step too large")) << r.stop_message;
  EXPECT_EQ(r.stop_cause, Cause::swelling_rate);
  s.steps = 200000;
  const RunResult slow = run_oedometer(s, RunOptions{});
  EXPECT_TRUE(slow.complete) << slow.stop_message;
}

TEST(DemSimulation, RefusesANonPositiveForce) {
  for (double f : {0.0, -1.0}) {
    try {
      run_oedometer(reduced(f), RunOptions{});
      FAIL() << f;
    } catch (const swelldem::InputError& e) {
      EXPECT_TRUE(contains(e.what(), "F > 0")) << e.what();
      EXPECT_TRUE(contains(e.what(), "0.01 N")) << e.what();
    }
  }
}

TEST(DemSimulation, CsvAndSummaryCarryTheDocumentedFields) {
  Scene s = reduced(0.5);
  s.n_particles = 30;
  s.steps = 3000;
  s.curve_points = 5;
  const RunResult r = run_oedometer(s, RunOptions{});
  const std::string csv = swelldem::report::curve_csv(r);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "step,t,x,h,dh_h0,kinetic_energy,unbalanced_force,max_overlap_ratio,coordination");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7);  // header + x = 0 + 5 points
  const auto j = swelldem::report::summary_json(s, r);
  for (const char* key : {"h0", "peak_dh_h0", "peak_x", "final_dh_h0", "steps", "wall_s", "particle_steps_per_s",
                          "complete", "scene"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["steps"].get<long>(), r.steps);
  EXPECT_EQ(r.swelling_steps, 3000);
  EXPECT_EQ(r.steps, r.deposition_steps + r.loading_steps + r.swelling_steps);
}

TEST(DemSimulation, QuasiStaticDriverRuns) {
  Scene s = small_quasi_static(0.5, 1e-3);
  const RunResult r = run_oedometer(s, RunOptions{});
  ASSERT_TRUE(r.complete) << r.stop_message;
  ASSERT_EQ(r.curve.size(), 11u);
  EXPECT_EQ(r.unconverged_increments, 0);
  for (std::size_t i = 1; i < r.curve.size(); ++i) EXPECT_LT(r.curve[i].unbalanced_force, 1e-3);  // each increment relaxed
  EXPECT_NEAR(r.curve.back().x, 0.99 * 0.5, 1e-12);
}

TEST(DemSimulation, QuasiStaticCheckIntervalEndsRelaxationsSooner) {
  Scene s = small_quasi_static(0.5, 1e-2);
  const RunResult every100 = run_oedometer(s, RunOptions{});
  s.qs_check_every = 1;
  const RunResult every1 = run_oedometer(s, RunOptions{});
  ASSERT_TRUE(every100.complete && every1.complete);
  EXPECT_EQ(every100.unconverged_increments, 0);
  EXPECT_EQ(every1.unconverged_increments, 0);
  EXPECT_EQ(every100.swelling_steps % 100, 0);  // every relaxation lasted a multiple of the interval
  EXPECT_NE(every1.swelling_steps % 100, 0);
  EXPECT_LT(every1.swelling_steps, every100.swelling_steps);
  EXPECT_EQ(every1.h0, every100.h0);  // the preparation does not use it
  for (std::size_t i = 1; i < every1.curve.size(); ++i) EXPECT_LT(every1.curve[i].unbalanced_force, 1e-2);
}

TEST(DemSimulation, QuasiStaticRelaxationDampingLeavesThePreparationAlone) {
  Scene s = small_quasi_static(0.5, 1e-3);
  const RunResult scene_damping = run_oedometer(s, RunOptions{});
  s.qs_local_damping = s.local_damping;  // the same value given explicitly: the same bits
  const RunResult same = run_oedometer(s, RunOptions{});
  s.qs_local_damping = 0.6;
  const RunResult heavier = run_oedometer(s, RunOptions{});
  ASSERT_TRUE(scene_damping.complete && same.complete && heavier.complete);
  ASSERT_EQ(same.curve.size(), scene_damping.curve.size());
  for (std::size_t i = 0; i < same.curve.size(); ++i) EXPECT_EQ(same.curve[i].dh_h0, scene_damping.curve[i].dh_h0);
  EXPECT_EQ(heavier.h0, scene_damping.h0);  // the packing is prepared with the scene's local_damping
  EXPECT_NE(heavier.swelling_steps, scene_damping.swelling_steps);  // the relaxations used the other damping
  for (std::size_t i = 1; i < heavier.curve.size(); ++i) EXPECT_LT(heavier.curve[i].unbalanced_force, 1e-3);
}

// Deviation of each point's dh/h0 from the straight line through the two points before it
// (the quantity the adaptive driver keeps near qs_curve_tolerance, docs/model.md), from the 3rd
// point on; and its median.
std::vector<double> line_deviations(const RunResult& r) {
  std::vector<double> d;
  for (std::size_t i = 2; i < r.curve.size(); ++i) {
    const CurvePoint &a = r.curve[i - 2], &b = r.curve[i - 1], &c = r.curve[i];
    d.push_back(std::abs(c.dh_h0 - (b.dh_h0 + (b.dh_h0 - a.dh_h0) / (b.x - a.x) * (c.x - b.x))));
  }
  return d;
}
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The promise of qs_curve_tolerance > 0: the deviation from the straight-line extrapolation is
// kept near the tolerance (with fixed increments on this curve it is 20 times larger), by small
// increments near the peak of dh/h0 (where the curve bends) and large ones where it is straight,
// always between dx0/16 and 4 dx0 (dx0 = x_end / curve_points).
TEST(DemSimulation, AdaptiveQuasiStaticIncrementsFollowTheCurvature) {
  const double tol = 2e-4;
  Scene s = small_quasi_static(5.0, 1e-3);
  const RunResult fixed = run_oedometer(s, RunOptions{});
  s.qs_curve_tolerance = tol;
  const RunResult r = run_oedometer(s, RunOptions{});
  ASSERT_TRUE(r.complete && fixed.complete) << r.stop_message << fixed.stop_message;
  const double dx0 = 0.99 * 0.5 / 10;
  double smallest = 1, largest = 0, smallest_after_peak = 1;
  for (std::size_t i = 1; i < r.curve.size(); ++i) {
    const double dx = r.curve[i].x - r.curve[i - 1].x;
    EXPECT_LE(dx, 4 * dx0 * (1 + 1e-9));
    if (i + 1 == r.curve.size()) break;  // the last increment is cut at x_end
    EXPECT_GE(dx, dx0 / 16 * (1 - 1e-9));
    if (r.curve[i].x > r.peak_x && r.curve[i].x < r.peak_x + 0.1)
      smallest_after_peak = std::min(smallest_after_peak, dx);
    smallest = std::min(smallest, dx);
    largest = std::max(largest, dx);
  }
  EXPECT_NEAR(r.curve.back().x, 0.99 * 0.5, 1e-12);
  // Near the tolerance (the median point within a factor 3), where fixed increments miss it by far.
  const double adaptive_dev = median(line_deviations(r)), fixed_dev = median(line_deviations(fixed));
  EXPECT_GT(adaptive_dev, tol / 3);
  EXPECT_LT(adaptive_dev, 3 * tol);
  EXPECT_GT(fixed_dev, 10 * tol);
  // The curve bends at its peak (x ~ 0.1, a dilation then a compaction): the increments shrink
  // there to a quarter of dx0 or less, within 0.1 of x after it, and more than twice as many points.
  // (It bends again near x = 0.42, where the softening of eq. 2 levels off: increments as small.)
  EXPECT_LE(smallest_after_peak, dx0 / 4);
  EXPECT_GE(largest, 2 * smallest);
  EXPECT_GT(r.curve.size(), 2 * fixed.curve.size());
}

}  // namespace
