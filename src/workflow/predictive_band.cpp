#include "swelldem/workflow/predictive_band.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "swelldem/error.hpp"
#include "swelldem/fit/stiffness_fit.hpp"

namespace swelldem {
namespace {

// Linear interpolation of a sampled function (x increasing) at x inside its range.
double at(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  const auto it = std::lower_bound(xs.begin(), xs.end(), x);
  if (it == xs.begin()) return ys.front();
  if (it == xs.end()) return ys.back();
  const auto i = static_cast<std::size_t>(it - xs.begin());
  const double t = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
  return ys[i - 1] + t * (ys[i] - ys[i - 1]);
}

}  // namespace

PredictedCurve PredictiveBand::mean_curve() const { return make_predicted_curve(x, mean, "ensemble mean"); }

PredictiveBand predictive_band(const std::vector<PredictedCurve>& curves, const std::vector<double>& grid) {
  if (curves.empty()) throw InputError("a band needs at least one member curve");
  PredictiveBand b;
  const auto n = static_cast<double>(curves.size());
  b.members = static_cast<int>(curves.size());
  b.t = curves.size() > 1 ? fit::student_t95(n - 1.0) : 0.0;
  b.factor = curves.size() > 1 ? b.t * std::sqrt(1.0 + 1.0 / n) : 0.0;
  std::vector<double> v(curves.size());
  for (double x : grid) {
    bool all = true;
    for (std::size_t c = 0; c < curves.size() && all; ++c) {
      const auto y = interpolate(curves[c], x);
      all = y.has_value();
      if (all) v[c] = *y;
    }
    if (!all) continue;
    double mean = 0, var = 0;
    for (double y : v) mean += y / n;
    for (double y : v) var += curves.size() > 1 ? (y - mean) * (y - mean) / (n - 1.0) : 0.0;
    const double sd = std::sqrt(var);
    b.x.push_back(x);
    b.mean.push_back(mean);
    b.sd.push_back(sd);
    b.lo.push_back(mean - b.factor * sd);
    b.hi.push_back(mean + b.factor * sd);
  }
  if (b.x.size() < 2) throw InputError("the member curves share fewer than 2 points of the grid");
  return b;
}

double PredictiveBand::half_width(double sd) const {
  if (noise_sd == 0.0) return factor * sd;
  return std::sqrt(factor * sd * (factor * sd) + t * noise_sd * (t * noise_sd));
}

PredictiveBand with_measurement_noise(PredictiveBand band, double noise_sd) {
  if (!(noise_sd >= 0.0 && std::isfinite(noise_sd)))
    throw InputError(fmt::format("the measurement's noise sd = {} must be >= 0", noise_sd));
  band.noise_sd = noise_sd;
  for (std::size_t k = 0; k < band.x.size(); ++k) {
    const double half = band.half_width(band.sd[k]);
    band.lo[k] = band.mean[k] - half;
    band.hi[k] = band.mean[k] + half;
  }
  return band;
}

BandComparison compare_with_band(const MeasuredCurve& measured, const PredictiveBand& band,
                                 const CompareOptions& options) {
  BandComparison out;
  out.against_mean = compare(measured, band.mean_curve(), options);
  const double n = band.members, inflate = n > 0 ? std::sqrt(1.0 + 1.0 / n) : 1.0;
  std::size_t inside = 0;
  for (const auto& p : out.against_mean.points) {
    const double sd = at(band.x, band.sd, p.x), mean = p.predicted;
    const double half = band.half_width(sd);
    // the sd of (measured − mean): the members' sd (1 + 1/N) and the measurement's noise
    const double spread = band.noise_sd == 0.0 ? sd * inflate : std::sqrt(sd * inflate * (sd * inflate) + band.noise_sd * band.noise_sd);
    BandPoint q{p.line, p.time, p.x, p.measured, mean, mean - half, mean + half,
                spread > 0 ? (p.measured - mean) / spread : std::numeric_limits<double>::quiet_NaN(),
                std::abs(p.measured - mean) <= half};
    inside += q.inside ? 1 : 0;
    out.points.push_back(q);
  }
  out.inside_fraction = out.points.empty() ? 0.0 : static_cast<double>(inside) / static_cast<double>(out.points.size());
  return out;
}

}  // namespace swelldem
