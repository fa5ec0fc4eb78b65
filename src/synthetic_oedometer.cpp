#include "swelldem/synthetic_oedometer.hpp"

#include <fmt/format.h>

#include "swelldem/compare.hpp"
#include "swelldem/error.hpp"
#include "swelldem/material.hpp"
#include "swelldem/random.hpp"

namespace swelldem {

std::string synthetic_oedometer_csv(const dem::RunResult& run, double x_max, const SyntheticOedometerOptions& o) {
  const PredictedCurve curve = predicted_curve_of(run.curve, "DEM run");
  const GrowthLaw growth(x_max, o.tau_h * 3600.0);
  Rng rng(o.noise_seed);
  std::string csv = "time_h,dh_h0_percent\n";
  for (double t_h = o.dt_h; t_h <= o.t_end_h + 1e-9; t_h += o.dt_h) {
    const double xi = growth.x(t_h * 3600.0);  // eq. 3
    const auto v = interpolate(curve, xi);
    if (!v)
      throw InputError(fmt::format("t = {} h maps to x = {:.4f}, beyond the DEM run's x range [0, {:.4f}]", t_h, xi,
                                   curve.x.back()));
    csv += fmt::format("{:.2f},{:.4f}\n", t_h, 100.0 * (*v + o.noise * rng.normal()));
  }
  return csv;
}

}  // namespace swelldem
