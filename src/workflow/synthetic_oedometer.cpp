#include "swelldem/workflow/synthetic_oedometer.hpp"

#include <cmath>

#include <fmt/format.h>

#include "swelldem/compare/compare.hpp"
#include "swelldem/error.hpp"
#include "swelldem/material.hpp"
#include "swelldem/random.hpp"

namespace swelldem {

void check_synthetic_oedometer(const dem::Scene& scene, const SyntheticOedometerOptions& o) {
  auto positive = [](double v, const char* option) {
    if (!(v > 0.0) || !std::isfinite(v)) throw InputError(fmt::format("{}: must be a finite number > 0, got {}", option, v));
  };
  positive(o.tau_h, "--tau-h");
  positive(o.dt_h, "--dt-h");
  positive(o.t_end_h, "--t-end-h");
  if (!(o.noise >= 0.0) || !std::isfinite(o.noise))
    throw InputError(fmt::format("--noise: must be a finite number >= 0, got {}", o.noise));
  if (o.dt_h > o.t_end_h + 1e-9)
    throw InputError(fmt::format("--dt-h: the first sample ({} h) is after --t-end-h {} h: no sample", o.dt_h, o.t_end_h));
  const double x_end = scene.x_end_fraction * scene.x_max;
  const GrowthLaw growth(scene.x_max, o.tau_h * 3600.0);
  const double x_last = growth.x(o.t_end_h * 3600.0);  // eq. 3
  if (x_last > x_end * (1.0 + 1e-12)) {
    const double t_max_h = growth.t_of_x(x_end) / 3600.0;
    throw InputError(fmt::format(
        "--t-end-h: t = {} h maps to x = {:.4f} with tau = {} h (eq. 3), beyond the DEM run's x range [0, {:.4f}] "
        "(x_end_fraction {} of x_max {}); use --t-end-h <= {:.4g}, a longer --tau-h or a larger x_end_fraction",
        o.t_end_h, x_last, o.tau_h, x_end, scene.x_end_fraction, scene.x_max, t_max_h));
  }
}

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
