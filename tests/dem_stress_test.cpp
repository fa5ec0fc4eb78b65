// Stability stress tests (CTest label `stress`, the reduced set that CI runs):
// extreme loads, softening, softening rates, time-step factors, particle counts and swelling on a
// 40-particle scene; the check is tests/support/stress_check.hpp. The full set (407 and 5000
// particles) is dem_stress_full_test.cpp, label `stress_full`.
#include <cmath>
#include <ostream>
#include <string>

#include <gtest/gtest.h>

#include "support/stress_check.hpp"
#include "swelldem/dem/simulation.hpp"

namespace {
using namespace swelldem::dem;

struct Case {
  const char* name;
  const char* key;
  const char* value;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }  // test names without raw bytes

class DemStress : public ::testing::TestWithParam<Case> {};

TEST_P(DemStress, BoundedCurveOrDocumentedStop) {
  Scene s;
  s.n_particles = 40;
  s.steps = 4000;
  s.curve_points = 8;
  set_override(s, std::string(GetParam().key) + "=" + GetParam().value);
  swelldem::test::expect_bounded_or_documented_stop(s, run_oedometer(s, RunOptions{}));
}

INSTANTIATE_TEST_SUITE_P(Extremes, DemStress,
                         ::testing::Values(Case{"F_1e_4", "force", "1e-4"}, Case{"F_50", "force", "50"},
                                           Case{"beta_1e_4", "beta_k", "1e-4"}, Case{"beta_1", "beta_k", "1"},
                                           Case{"gamma_0", "gamma_k", "0"}, Case{"gamma_100", "gamma_k", "100"},
                                           Case{"dt_safety_0_05", "dt_safety", "0.05"},
                                           Case{"dt_safety_2", "dt_safety", "2"}, Case{"n_2", "n_particles", "2"},
                                           Case{"n_200", "n_particles", "200"}, Case{"x_max_2", "x_max", "2"}),
                         [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.name); });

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
