// compare/compare.hpp — measured against predicted Δh/h0 curves.
//
// A measured oedometer curve comes on an x axis or on a time axis; a time axis
// is mapped to x with eq. 3, with τ either given or fitted by Ceres so that
// the prediction matches best. The prediction (a DEM curve.csv, x increasing)
// is interpolated linearly in x at each measured point — DEM curves are
// recorded densely, so linear interpolation adds no error above the DEM's own
// noise, and it never invents extrema. Points outside the predicted x range
// are never extrapolated: they are listed and left out of every metric.
// Residuals are predicted − measured, so a positive bias means the model
// over-predicts the height change. A fitted τ is bounded below so that every
// measured time maps inside the predicted x range: the fit cannot improve by
// pushing disagreeing points out of the comparison.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "swelldem/io/table.hpp"

namespace swelldem {

struct MeasuredCurve {
  std::string file;
  bool has_time = false;          // true: `time` holds seconds and x must be mapped
  std::vector<double> time;       // s since the swelling start (when has_time)
  std::vector<double> x;          // fraction (when !has_time)
  std::vector<double> dh_h0;      // fraction
  std::vector<long> line;         // file line of each point
  // A logger file's readings before the swelling start t0 (time < 0 here, s),
  // for figures; they take no part in a comparison.
  std::vector<double> before_time, before_dh_h0;
  std::vector<long> before_line;
};

// How a logger file's readings become Δh/h0 against the time since swelling.
struct LoggerOptions {
  double t0 = 0.0;                // s on the file's time axis: the swelling start (readings before it are set aside)
  double h0 = 0.0;                // m: sample height at t0, needed for a settlement or swell reading (0: none given)
  std::string t0_stamp;           // or the swelling start as a clock stamp, for a file with clock stamps ("": t0)
};

// Roles (io/columns.hpp; the --column ROLE in brackets), read with the header
// rules of every lab file (`Time (h)`, `Δh/h0 [%]`, a units row, metadata
// lines, `;` and decimal commas):
//   [x]      x, a fraction (no unit)                     } exactly one axis
//   [time]   time, elapsed time; s, min or h             }
//   [clock]  clock, timestamp, date/time, datetime: ISO  }
//            8601 date-times (io/clock_stamp.hpp), the time counted from the first stamp
//   [dh_h0]  dh_h0, dh/h0, Δh/h0: a fraction (no unit) or in % (dh_h0_percent)
// or, as a logger writes it, instead of dh_h0 (exactly one of the four):
//   [height]     height, h, sample height; any length unit: Δh/h0 = (h − h0)/h0
//                with h0 the reading at the swelling start t0 (without a
//                reading at t0: the last one before it)
//   [settlement] settlement, dial, dial reading, lvdt, compression; any length
//                unit, positive when the sample gets shorter: Δh/h0 = −(s − s0)/h0
//   [swell]      swell, heave, expansion; positive when the sample grows: (w − w0)/h0
//                (settlement and swell need h0, LoggerOptions::h0 / --h0-mm)
// With a time axis, readings before logger.t0 are kept apart (before_*) and
// the time is counted from t0. With clock stamps t0 is on the elapsed axis
// (since the first stamp), or given as a stamp (logger.t0_stamp, at or after the first).
// Other columns are ignored. The axis must increase strictly from row to row:
// a repeated or out-of-order point is refused with its line, never sorted.
MeasuredCurve read_measured_curve(const std::string& path, const io::ReadOptions& input = {},
                                  const LoggerOptions& logger = {});
// The same for text in memory; `name` is used in messages.
MeasuredCurve parse_measured_curve(std::string_view text, const std::string& name, const io::ReadOptions& input = {},
                                   const LoggerOptions& logger = {});

// The ROLE words of --column for a measured curve.
std::vector<std::string> measured_column_roles();

struct PredictedCurve {
  std::string file;
  std::vector<double> x, dh_h0;   // x non-decreasing
};

// Reads the `x` and `dh_h0` columns of a DEM curve.csv (other columns ignored).
PredictedCurve read_predicted_curve(const std::string& path);
// Validates a curve made in memory (x finite and non-decreasing, >= 2 points).
PredictedCurve make_predicted_curve(std::vector<double> x, std::vector<double> dh_h0, std::string name = "prediction");

// The same from any sequence of points with members `x` and `dh_h0` (a DEM
// RunResult's curve, for one).
template <class Points>
PredictedCurve predicted_curve_of(const Points& points, std::string name = "prediction") {
  std::vector<double> x, dh_h0;
  for (const auto& p : points) {
    x.push_back(p.x);
    dh_h0.push_back(p.dh_h0);
  }
  return make_predicted_curve(std::move(x), std::move(dh_h0), std::move(name));
}

// Linear interpolation of the prediction at x; nullopt outside [x.front(), x.back()].
std::optional<double> interpolate(const PredictedCurve& curve, double x);

struct CompareOptions {
  std::optional<double> tau;      // s; when unset and the curve has a time axis, τ is fitted
  double x_max = 0.5;             // eq. 3 asymptote for a time axis
};

struct ComparePoint {
  long line;
  double time;                    // s, NaN without a time axis
  double x, measured, predicted, residual;  // residual = predicted − measured
};

struct ExcludedPoint {
  long line;
  double x;
  std::string reason;
};

struct CompareResult {
  std::vector<ComparePoint> points;
  std::vector<ExcludedPoint> excluded;
  double rmse = 0, mae = 0, max_abs = 0, bias = 0, r2 = 0;
  bool has_time = false;
  bool tau_fitted = false;
  double tau = 0;                 // s, when has_time
  double tau_se = 0;              // s, standard error when fitted
  double x_max = 0;
  // A logger's readings before the swelling start (time < 0, s; Δh/h0), as the measured curve
  // holds them: left out of every metric, carried for the figures.
  std::vector<double> before_time, before_measured;
};

// Throws InputError when fewer than 2 points fall inside the predicted range
// or a time axis comes with x_max or τ not finite and > 0; NumericalError
// when the τ fit does not converge or τ cannot be identified (the best τ is
// the longest searched, the covariance is rank-deficient, or the 95 %
// interval τ ± 1.96 se reaches 0).
CompareResult compare(const MeasuredCurve& measured, const PredictedCurve& predicted, const CompareOptions& options);

}  // namespace swelldem
