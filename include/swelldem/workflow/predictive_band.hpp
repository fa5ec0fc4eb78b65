// workflow/predictive_band.hpp — the statistics of an ensemble prediction: the predictive band of
// its member curves, and where a measured curve falls in it.
//
// A lab sample is one packing with parameters known only to their uncertainty, so the prediction
// for it is a distribution: members that each draw a new packing and a parameter vector from the
// fit's covariance (ensemble_run.hpp runs them, parameter_draws.hpp draws the parameters).
// predictive_band() summarises N member curves at each x by their mean and standard
// deviation s and gives the 95 % prediction interval for one more member,
//   mean ± t(N−1, 0.975) · s · sqrt(1 + 1/N)
// (the band for a new draw from a normal population whose mean and sd are estimated from N
// samples; with few members a 2.5–97.5 % quantile of the members is far too narrow). It covers
// the DEM's own scatter (packings and parameters), not the noise of a measurement; a measured
// point also carries its own noise σ, and with_measurement_noise() gives the band for one
// measured point, mean ± t(N−1, 0.975) · sqrt(s² (1 + 1/N) + σ²).
// compare_with_band() maps a measured curve onto the band (a time axis through eq. 3 with τ given
// or fitted against the mean, as compare() does) and reports, per point, the mean, the band and
// z = (measured − mean) / sqrt(s² (1 + 1/N) + σ²), and overall the fraction inside, RMSE, bias and
// max of the measurement against the mean.
#pragma once

#include <vector>

#include "swelldem/compare/compare.hpp"

namespace swelldem {

struct PredictiveBand {
  std::vector<double> x, mean, sd, lo, hi;  // sd: of the members; lo/hi: mean ∓ factor · sd
  int members = 0;
  double factor = 0.0;  // t(N−1, 0.975) · sqrt(1 + 1/N); 0 for a single member (no band)
  double t = 0.0;       // t(N−1, 0.975); 0 for a single member
  double noise_sd = 0.0;  // σ, a measurement's noise the band includes (with_measurement_noise); 0 = none
  // Half-width at a point where the members' sd is `sd`: t · sqrt(sd² (1 + 1/N) + σ²).
  double half_width(double sd) const;
  PredictedCurve mean_curve() const;
};

// The band of `curves` at each x of `grid` inside every curve's range (no extrapolation). Needs
// at least one curve; with one, sd = 0 and the band is the curve.
PredictiveBand predictive_band(const std::vector<PredictedCurve>& curves, const std::vector<double>& grid);

// The band for one measured point whose own noise has standard deviation noise_sd (in Δh/h0):
// lo and hi widened to mean ∓ half_width(sd). noise_sd = 0 leaves the band as it is.
PredictiveBand with_measurement_noise(PredictiveBand band, double noise_sd);

struct BandPoint {
  long line;
  double time;                 // s, NaN without a time axis
  double x, measured, mean, lo, hi;
  double z;                    // (measured − mean) / sqrt(sd² (1 + 1/N) + σ²); NaN where that is 0
  bool inside;                 // lo <= measured <= hi
};

struct BandComparison {
  CompareResult against_mean;  // the measurement against the mean curve (τ, RMSE, bias, max, R²)
  std::vector<BandPoint> points;
  double inside_fraction = 0;  // of the compared points
};

BandComparison compare_with_band(const MeasuredCurve& measured, const PredictiveBand& band,
                                 const CompareOptions& options);

}  // namespace swelldem
