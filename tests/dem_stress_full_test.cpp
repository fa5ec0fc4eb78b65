// Stability stress tests, the full set (CTest label `stress_full`; about 3.5 min on
// one core, so not in CI — CI runs the reduced `stress` set of dem_stress_test.cpp). Every extreme
// of the stress set on the default 407-particle scene, and 5000 particles (in a box widened to 56 mm so
// the packing keeps the default's aspect ratio), each with a short swelling phase (40 000 steps;
// F = 1e-4 N also at the default 800 000 steps, since 40 000 steps throw so light a packing apart,
// a documented stop): it must end with a finite, bounded curve or the documented stop (tests/support/stress_check.hpp).
// Run: cd build && ctest -L stress_full --output-on-failure
#include <ostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/stress_check.hpp"
#include "swelldem/dem/simulation.hpp"

namespace {
using namespace swelldem::dem;

struct Case {
  const char* name;
  std::vector<std::string> overrides;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }  // test names without raw bytes

class DemStressFull : public ::testing::TestWithParam<Case> {};

TEST_P(DemStressFull, BoundedCurveOrDocumentedStop) {
  Scene s;  // the default scene: 407 particles, F = 0.5 N
  s.steps = 40000;
  s.curve_points = 20;
  for (const auto& o : GetParam().overrides) set_override(s, o);
  swelldem::test::expect_bounded_or_documented_stop(s, run_oedometer(s, RunOptions{}));
}

INSTANTIATE_TEST_SUITE_P(
    Extremes, DemStressFull,
    ::testing::Values(Case{"F_1e_4", {"force=1e-4"}}, Case{"F_1e_4_slow", {"force=1e-4", "steps=800000"}},
                      Case{"F_50", {"force=50"}},
                      Case{"beta_1e_4", {"beta_k=1e-4"}}, Case{"beta_1", {"beta_k=1"}},
                      Case{"gamma_0", {"gamma_k=0"}}, Case{"gamma_100", {"gamma_k=100"}},
                      Case{"dt_safety_0_05", {"dt_safety=0.05"}}, Case{"dt_safety_2", {"dt_safety=2"}},
                      Case{"n_2", {"n_particles=2"}}, Case{"x_max_2", {"x_max=2"}},
                      Case{"n_5000", {"n_particles=5000", "width=0.056"}},
                      Case{"n_5000_F_50", {"n_particles=5000", "width=0.056", "force=50"}}),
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
