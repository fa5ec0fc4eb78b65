// Tests for include/swelldem/workflow/synthetic_oedometer.hpp: the options are refused before the DEM runs
// when the last sample time maps beyond the run's x range (eq. 3), or a time or the noise is out
// of range.
#include "swelldem/workflow/synthetic_oedometer.hpp"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "swelldem/error.hpp"

namespace swelldem {
namespace {

std::string refusal(const dem::Scene& scene, const SyntheticOedometerOptions& o) {
  try {
    check_synthetic_oedometer(scene, o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SyntheticOedometer, TheLastTimeMustMapInsideTheRunsXRange) {
  dem::Scene scene;  // x_max = 0.5, x_end_fraction = 0.99: the run ends at x = 0.495
  SyntheticOedometerOptions o;
  o.tau_h = 6.0;
  // eq. 3: x(t) = 0.495 at t = tau ln(1 / (1 - 0.99)) = 6 h x 4.605 = 27.63 h.
  const double t_edge = 6.0 * std::log(100.0);
  o.t_end_h = t_edge * (1 - 1e-9);
  EXPECT_EQ(refusal(scene, o), "");
  o.t_end_h = t_edge * 1.001;
  const auto why = refusal(scene, o);
  EXPECT_NE(why.find("--t-end-h"), std::string::npos) << why;
  EXPECT_NE(why.find("--t-end-h <= 27.63"), std::string::npos) << why;
  // A larger x_end_fraction makes room.
  scene.x_end_fraction = 0.999;
  EXPECT_EQ(refusal(scene, o), "");
}

TEST(SyntheticOedometer, TimesAndNoiseInRange) {
  const dem::Scene scene;
  for (double v : {0.0, -1.0, std::nan(""), HUGE_VAL}) {
    SyntheticOedometerOptions o;
    o.tau_h = v;
    EXPECT_NE(refusal(scene, o).find("--tau-h"), std::string::npos) << v;
    o = {};
    o.dt_h = v;
    EXPECT_NE(refusal(scene, o).find("--dt-h"), std::string::npos) << v;
  }
  SyntheticOedometerOptions o;
  o.noise = -1e-3;
  EXPECT_NE(refusal(scene, o).find("--noise"), std::string::npos);
  o = {};
  o.dt_h = 30.0;  // after the last time: no sample
  EXPECT_NE(refusal(scene, o).find("no sample"), std::string::npos);
}

}  // namespace
}  // namespace swelldem
