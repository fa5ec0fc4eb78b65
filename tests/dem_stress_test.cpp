// Stability stress tests (CTest label `stress`, the reduced set that CI runs):
// extreme loads, softening, softening rates, time-step factors, particle counts and swelling on a
// 40-particle scene, 4000 swelling steps. Each extreme has its documented outcome (docs/model.md,
// "Stability guards"): the guard that stops it and the cause it names, or a complete curve with
// the properties of its physics; the check is tests/support/stress_check.hpp. The full set (407
// and 5000 particles) is dem_stress_full_test.cpp, label `stress_full`.
#include <cmath>
#include <ostream>
#include <string>

#include <gtest/gtest.h>

#include "support/stress_check.hpp"
#include "swelldem/dem/simulation.hpp"

namespace {
using namespace swelldem::dem;
using swelldem::test::completes;
using swelldem::test::Outcome;
using swelldem::test::stops;

struct Case {
  const char* name;
  const char* key;
  const char* value;
  Outcome outcome;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }  // test names without raw bytes

Scene stress_scene() {
  Scene s;
  s.n_particles = 40;
  s.steps = 4000;
  s.curve_points = 8;
  return s;
}

// No softening (beta_k = 1 or gamma_k = 0: k = k0 throughout, eq. 2): the particles only swell and
// the packing dilates at every point.
void rises_throughout(const Scene&, const RunResult& r) {
  for (std::size_t i = 1; i < r.curve.size(); ++i) EXPECT_GT(r.curve[i].dh_h0, r.curve[i - 1].dh_h0) << i;
}
// Softening wins over swelling in the end: a dilation peak inside the run, then below h0.
void dilates_then_compacts(const Scene&, const RunResult& r) {
  EXPECT_GT(r.peak_dh_h0, 0.01);
  EXPECT_LT(r.peak_x, r.curve.back().x);
  EXPECT_LT(r.final_dh_h0, 0.0);
}
// Softening at once (gamma_k = 100: k is beta_k k0 from x ~ 0.05 on): the packing first sinks
// below h0, then the swelling lifts it at every later point.
void sinks_then_rises(const Scene&, const RunResult& r) {
  EXPECT_LT(r.curve[1].dh_h0, -0.01);
  for (std::size_t i = 2; i < r.curve.size(); ++i) EXPECT_GT(r.curve[i].dh_h0, r.curve[i - 1].dh_h0) << i;
}
// The default softening (beta_k = 0.01): the overlaps grow as the particles soften, and the
// packing ends above h0 (dilation) or below it (compaction) as the case says.
void softens_and_ends(const RunResult& r, bool above) {
  EXPECT_GT(r.curve.back().max_overlap_ratio, 5 * r.curve.front().max_overlap_ratio);
  if (above) EXPECT_GT(r.final_dh_h0, 0.0);
  else EXPECT_LT(r.final_dh_h0, 0.0);
}
void softens_and_dilates(const Scene&, const RunResult& r) { softens_and_ends(r, true); }
void softens_and_compacts(const Scene&, const RunResult& r) { softens_and_ends(r, false); }
// x runs to x_end_fraction x_max whatever x_max.
void reaches_x_end(const Scene& s, const RunResult& r) {
  EXPECT_NEAR(r.curve.back().x, s.x_end_fraction * s.x_max, 1e-9);
  softens_and_dilates(s, r);
}

class DemStress : public ::testing::TestWithParam<Case> {};

TEST_P(DemStress, DocumentedOutcome) {
  Scene s = stress_scene();
  set_override(s, std::string(GetParam().key) + "=" + GetParam().value);
  swelldem::test::expect_outcome(s, run_oedometer(s, RunOptions{}), GetParam().outcome);
}

INSTANTIATE_TEST_SUITE_P(
    Extremes, DemStress,
    ::testing::Values(
        // So light a load that x to 0.5 in 4000 steps throws the packing: the energy guard, the swelling rate.
        Case{"F_1e_4", "force", "1e-4", stops(Guard::kinetic_energy, Cause::swelling_rate)},
        // 100 times the default load: the softened particles overlap past the guard under it.
        Case{"F_50", "force", "50", stops(Guard::overlap, Cause::load)},
        Case{"beta_1e_4", "beta_k", "1e-4", completes(dilates_then_compacts)},
        Case{"beta_1", "beta_k", "1", completes(rises_throughout)},
        Case{"gamma_0", "gamma_k", "0", completes(rises_throughout)},
        Case{"gamma_100", "gamma_k", "100", completes(sinks_then_rises)},
        Case{"dt_safety_0_05", "dt_safety", "0.05", completes(softens_and_dilates)},
        // omega dt = 2 for the stiffest contact: particles jump into each other in the deposition.
        Case{"dt_safety_2", "dt_safety", "2", stops(Guard::overlap, Cause::time_step)},
        Case{"n_2", "n_particles", "2", completes(softens_and_compacts)},
        Case{"n_200", "n_particles", "200", completes(softens_and_dilates)},
        Case{"x_max_2", "x_max", "2", completes(reaches_x_end)}),
    [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.name); });

// beta_k = 1 and gamma_k = 0 are the same law (k = k0 at every x, eq. 2): the same curve, bit for bit.
TEST(DemStressSoftening, NoSofteningIsTheSameCurveHoweverSet) {
  Scene a = stress_scene(), b = stress_scene();
  a.beta_k = 1;
  b.gamma_k = 0;
  const RunResult ra = run_oedometer(a, RunOptions{}), rb = run_oedometer(b, RunOptions{});
  ASSERT_TRUE(ra.complete && rb.complete);
  ASSERT_EQ(ra.curve.size(), rb.curve.size());
  for (std::size_t i = 0; i < ra.curve.size(); ++i) EXPECT_EQ(ra.curve[i].dh_h0, rb.curve[i].dh_h0) << i;
}

// Halving the time step (same simulated time) must keep the curve. A random packing cannot show
// it: its rearrangements happen at slightly different x for any change of the arithmetic, so two
// equally valid 100-particle runs differ by 1-2e-2 (measured over seeds; docs/model.md). The
// two-particle column of the default scene (a box one particle wide: no rearrangement is
// possible) keeps everything else (Hertz-Mindlin, friction, gravity, damping, growth at the rate
// driver's pace): halving dt_safety from 0.3 to 0.15 changes dh/h0 by 5.4e-5 at most (0.15 ->
// 0.075: 1.0e-5, 0.075 -> 0.0375: 1.7e-4), so 1e-3 leaves room for platforms and still catches
// an integrator whose error does not shrink with dt.
TEST(DemStressTimeStep, HalvingTheStepKeepsTheCurve) {
  Scene s;
  s.n_particles = 2;
  s.width = 0.85e-3;  // one column: d_max = 0.8 mm
  s.steps = 40000;
  s.curve_points = 10;
  s.force = 0.5;
  swelldem::test::expect_curve_kept_when_dt_halved(s, 1e-3);
}

}  // namespace
