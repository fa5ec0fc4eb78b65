// Stability stress tests (CTest label `stress`, issue 6 item 5, reduced set): extreme loads,
// softening, softening rates, time-step factors, particle counts and swelling. Every case must end
// either with a finite, physically bounded curve or with the documented guard stop (a message
// naming the step, the particle and the likely cause) — never a hang, a crash or a silent garbage
// curve. Bound: -1 < dh/h0 < 2 [(1 + alpha_r x)^(2/3)] - 1 (a height can neither vanish nor grow
// more than twice as fast as the particles' cross-section).
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "swelldem/dem/simulation.hpp"

namespace {
using namespace swelldem::dem;

struct Case {
  const char* name;
  const char* key;
  const char* value;
};

class DemStress : public ::testing::TestWithParam<Case> {};

TEST_P(DemStress, BoundedCurveOrDocumentedStop) {
  Scene s;
  s.n_particles = 40;
  s.steps = 4000;
  s.curve_points = 8;
  set_override(s, std::string(GetParam().key) + "=" + GetParam().value);
  const RunResult r = run_oedometer(s, RunOptions{});
  if (!r.complete) {
    EXPECT_NE(r.stop_message.find("step "), std::string::npos) << r.stop_message;
    EXPECT_NE(r.stop_message.find("Likely cause"), std::string::npos) << r.stop_message;
  } else {
    EXPECT_EQ(r.curve.size(), 9u);
  }
  for (const auto& p : r.curve) {
    ASSERT_TRUE(std::isfinite(p.dh_h0) && std::isfinite(p.h) && std::isfinite(p.kinetic_energy));
    EXPECT_GT(p.dh_h0, -1.0);
    EXPECT_LT(p.dh_h0, 2.0 * std::pow(1.0 + s.alpha_r * p.x, 2.0 / 3.0) - 1.0) << "x = " << p.x;
    EXPECT_LE(p.max_overlap_ratio, s.overlap_guard);
  }
}

INSTANTIATE_TEST_SUITE_P(Extremes, DemStress,
                         ::testing::Values(Case{"F_1e_4", "force", "1e-4"}, Case{"F_50", "force", "50"},
                                           Case{"beta_1e_4", "beta_k", "1e-4"}, Case{"beta_1", "beta_k", "1"},
                                           Case{"gamma_0", "gamma_k", "0"}, Case{"gamma_100", "gamma_k", "100"},
                                           Case{"dt_safety_0_05", "dt_safety", "0.05"},
                                           Case{"dt_safety_2", "dt_safety", "2"}, Case{"n_2", "n_particles", "2"},
                                           Case{"n_200", "n_particles", "200"}, Case{"x_max_2", "x_max", "2"}),
                         [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.name); });

// Halving the time step (same simulated time) must not change the curve by more than 1e-2 in
// dh/h0 at F = 0.5 N, where the response is smooth (at high load the path is chaotic, SPEC §8).
// 1e-2 is the measured spread of this short, 100-particle run (about 0.9e-2 at x_end); a broken
// integrator changes it by far more.
TEST(DemStressTimeStep, HalvingTheStepKeepsTheCurve) {
  Scene s;
  s.n_particles = 100;
  s.steps = 40000;
  s.curve_points = 10;
  s.force = 0.5;
  const RunResult a = run_oedometer(s, RunOptions{});
  s.dt_safety /= 2;
  s.steps *= 2;  // the same simulated time: x follows eq. 3 in the step count
  const RunResult b = run_oedometer(s, RunOptions{});
  ASSERT_TRUE(a.complete && b.complete);
  ASSERT_EQ(a.curve.size(), b.curve.size());
  for (std::size_t i = 0; i < a.curve.size(); ++i) {
    EXPECT_NEAR(a.curve[i].x, b.curve[i].x, 2e-3);
    EXPECT_NEAR(a.curve[i].dh_h0, b.curve[i].dh_h0, 1e-2) << "x = " << a.curve[i].x;
  }
}

}  // namespace
