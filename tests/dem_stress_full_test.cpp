// Stability stress tests, the full set (CTest label `stress_full`; about 3.5 min on
// one core, so not in CI — CI runs the reduced `stress` set of dem_stress_test.cpp). Every extreme
// of the stress set on the default 407-particle scene, and 5000 particles (in a box widened to 56 mm so
// the packing keeps the default's aspect ratio), each with a short swelling phase (40 000 steps;
// F = 1e-4 N also at the default 800 000 steps, since 40 000 steps throw so light a packing apart,
// a documented stop): each must end with the outcome documented for it, the guard and cause that
// stop it or a complete, bounded curve with the properties of its physics (tests/support/stress_check.hpp).
// Run: cd build && ctest -L stress_full --output-on-failure
#include <cmath>
#include <ostream>
#include <string>
#include <vector>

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
  std::vector<std::string> overrides;
  Outcome outcome;
};

// Properties of a complete curve (the default softening, beta_k = 0.01, unless the case changes it).
void rises_throughout(const Scene&, const RunResult& r) {  // no softening: swelling alone
  for (std::size_t i = 1; i < r.curve.size(); ++i) EXPECT_GT(r.curve[i].dh_h0, r.curve[i - 1].dh_h0) << i;
}
// An almost free packing (F = 1e-4 N) swelled slowly keeps its packing fraction: h ~ the particles'
// cross-section, dh/h0 = (1 + alpha_r x)^(2/3) - 1 (eq. 1), to 2 % at the end.
void swells_freely(const Scene& s, const RunResult& r) {
  const double x = r.curve.back().x;
  EXPECT_NEAR(r.final_dh_h0 / (std::pow(1 + s.alpha_r * x, 2.0 / 3.0) - 1), 1.0, 0.02);
}
void softens(const Scene&, const RunResult& r) {  // the overlaps grow as the particles soften
  EXPECT_GT(r.curve.back().max_overlap_ratio, 5 * r.curve.front().max_overlap_ratio);
}
void softens_and_compacts(const Scene& s, const RunResult& r) {
  softens(s, r);
  EXPECT_LT(r.final_dh_h0, 0.0);
}
void dilates(const Scene&, const RunResult& r) { EXPECT_GT(r.final_dh_h0, 0.0); }
void softens_and_dilates(const Scene& s, const RunResult& r) {
  softens(s, r);
  EXPECT_GT(r.final_dh_h0, 0.0);
}

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }  // test names without raw bytes

class DemStressFull : public ::testing::TestWithParam<Case> {};

TEST_P(DemStressFull, DocumentedOutcome) {
  Scene s;  // the default scene: 407 particles, F = 0.5 N
  s.steps = 40000;
  s.curve_points = 20;
  for (const auto& o : GetParam().overrides) set_override(s, o);
  swelldem::test::expect_outcome(s, run_oedometer(s, RunOptions{}), GetParam().outcome);
}

INSTANTIATE_TEST_SUITE_P(
    Extremes, DemStressFull,
    ::testing::Values(
        // 40 000 steps throw so light a packing apart; swelled 20 times slower it completes.
        Case{"F_1e_4", {"force=1e-4"}, stops(Guard::thrown_apart, Cause::swelling_rate)},
        Case{"F_1e_4_slow", {"force=1e-4", "steps=800000"}, completes(swells_freely)},
        Case{"F_50", {"force=50"}, stops(Guard::overlap, Cause::load)},
        Case{"beta_1e_4", {"beta_k=1e-4"}, completes(softens)}, Case{"beta_1", {"beta_k=1"}, completes(rises_throughout)},
        Case{"gamma_0", {"gamma_k=0"}, completes(rises_throughout)}, Case{"gamma_100", {"gamma_k=100"}, completes(softens)},
        Case{"dt_safety_0_05", {"dt_safety=0.05"}, completes(softens_and_dilates)},
        Case{"dt_safety_2", {"dt_safety=2"}, stops(Guard::overlap, Cause::time_step)},
        Case{"n_2", {"n_particles=2"}, completes(softens_and_compacts)},
        Case{"x_max_2", {"x_max=2"}, completes(softens_and_dilates)},
        Case{"n_5000", {"n_particles=5000", "width=0.056"}, completes(dilates)},
        Case{"n_5000_F_50", {"n_particles=5000", "width=0.056", "force=50"}, stops(Guard::overlap, Cause::load)}),
    [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.name); });

// Halving the time step (same simulated time) on the default scene at F = 5 N, where packings are
// the least chaotic (docs/accuracy.md): the 4-seed mean of dh/h0 may move by no more than 5e-3.
// One packing can move by more near x_max, where the softened packing rearranges (6.2e-3 for
// seed 1); the mean of four is what converges.
TEST(DemStressFullTimeStep, HalvingTheStepKeepsTheSeedMean) {
  Scene s;
  s.force = 5.0;
  s.steps = 100000;
  s.curve_points = 20;
  swelldem::test::expect_seed_mean_kept_when_dt_halved(s, 4, 5e-3);
}

}  // namespace
