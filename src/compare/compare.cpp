#include "swelldem/compare/compare.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <ceres/ceres.h>
#include <fmt/format.h>

#include "swelldem/error.hpp"
#include "swelldem/io/clock_stamp.hpp"
#include "swelldem/io/columns.hpp"
#include "swelldem/io/input_file.hpp"
#include "swelldem/io/table.hpp"
#include "swelldem/io/units.hpp"
#include "swelldem/material.hpp"

namespace swelldem {
namespace {

constexpr io::Unit kDhUnits[] = {{"-", 1.0, ""},
                                 {"1", 1.0, ""},
                                 {"fraction", 1.0, ""},
                                 {"%", 0.01, "percent"},
                                 {"percent", 0.01, "percent"}};
const io::Role kMeasuredX{"x", "water content x (fraction)", {"x"}, io::kFractionUnits, 1.0, false, true};
const io::Role kTime{"time", "time", {"time", "elapsed time"}, io::kTimeUnits, std::nullopt, false, false};
const io::Role kClock{"clock", "clock time (ISO 8601 date-time, 2026-03-01T10:15:30)",
                      {"clock", "clock time", "timestamp", "time stamp", "datetime", "date time", "date/time",
                       "date_time", "date and time"},
                      {}, std::nullopt, false, false};
const io::Role kDhH0{"dh_h0", "relative height change dh/h0", {"dh_h0", "dh/h0", "\xCE\x94h/h0", "\xCE\xB4h/h0"},
                     kDhUnits, 1.0, false, false};
const io::Role kHeight{"height", "sample height", {"height", "h", "sample height"}, io::kLengthUnits, std::nullopt,
                       false, true};
const io::Role kSettlement{"settlement", "settlement (positive when the sample gets shorter)",
                           {"settlement", "dial", "dial reading", "lvdt", "compression"}, io::kLengthUnits,
                           std::nullopt, false, false};
const io::Role kSwell{"swell", "swell (positive when the sample grows)", {"swell", "heave", "expansion"},
                      io::kLengthUnits, std::nullopt, false, false};
const char* kExpectedMeasured =
    "expected a names row with an x axis (x, a fraction) or a time axis (time_s, 'Time (h)', ..., or clock stamps "
    "under timestamp, clock, 'Date/Time') and dh_h0 "
    "(a fraction) or dh_h0_percent ('\xCE\x94h/h0 [%]', ...), or a height ('Height (mm)'), settlement or swell "
    "reading";

double scalar(double v) { return v; }
template <class J>
double scalar(const J& j) {
  return j.a;
}

// Residual of one measured point for the τ fit: prediction at x(t; τ) (eq. 3)
// minus measurement. Outside the predicted range the end value is held, so the
// objective stays defined while τ moves; such points are excluded afterwards.
struct TauResidual {
  const PredictedCurve* curve;
  double t, measured, x_max;

  template <class T>
  bool operator()(const T* tau, T* r) const {
    using std::exp;
    const T x = x_max * (1.0 - exp(-t / tau[0]));  // eq. 3
    const auto& xs = curve->x;
    const auto& ys = curve->dh_h0;
    const double xv = scalar(x);
    if (xv <= xs.front()) {
      r[0] = T(ys.front() - measured);
    } else if (xv >= xs.back()) {
      r[0] = T(ys.back() - measured);
    } else {
      const auto i = static_cast<std::size_t>(std::upper_bound(xs.begin(), xs.end(), xv) - xs.begin());
      const double x0 = xs[i - 1], x1 = xs[i], y0 = ys[i - 1], y1 = ys[i];
      r[0] = y0 + (y1 - y0) * (x - x0) / (x1 - x0) - measured;
    }
    return true;
  }
};

double sse_at(const MeasuredCurve& m, const PredictedCurve& p, double x_max, double tau) {
  double s = 0.0;
  for (std::size_t i = 0; i < m.time.size(); ++i) {
    double r = 0.0;
    TauResidual{&p, m.time[i], m.dh_h0[i], x_max}(&tau, &r);
    s += r * r;
  }
  return s;
}

// A fitted τ is only reported when the data pin it down: its standard error
// is finite and its 95 % interval τ ± 1.96 se stays above 0.
void check_tau_identified(const MeasuredCurve& m, double tau, double se) {
  if (m.time.size() < 2) return;  // one point: no standard error, reported as such
  if (!std::isfinite(se))
    throw NumericalError(fmt::format("τ cannot be identified from {}: its covariance is rank-deficient at τ = {:.4g} s "
                                     "(the objective is flat there); give τ with --tau-h (hours)",
                                     m.file, tau));
  if (1.96 * se >= tau)
    throw NumericalError(fmt::format("τ cannot be identified from {}: τ = {:.4g} s with standard error {:.3g} s, so "
                                     "its 95 % interval reaches 0; the measured curve does not follow the "
                                     "prediction's shape; check the files or give τ with --tau-h (hours)",
                                     m.file, tau, se));
}

// τ that best maps the measured time axis onto the prediction: a log scan for
// a start that avoids local minima of the piecewise-linear objective, then a
// bounded Ceres refinement. Returns {tau, standard error}.
std::pair<double, double> fit_tau(const MeasuredCurve& m, const PredictedCurve& p, double x_max) {
  const double t_max = *std::max_element(m.time.begin(), m.time.end());
  if (!(t_max > 0.0)) throw InputError(fmt::format("{}: the time axis never exceeds 0, τ cannot be fitted", m.file));
  // No extrapolation, also while fitting: τ may not map the last measured
  // time beyond the predicted x range (eq. 3 solved for τ at x = x_end).
  // Without this bound a short τ could push the points that disagree out of
  // the range, where they would no longer count.
  const double x_end = p.x.back();
  const double tau_min = x_end < x_max ? std::max(t_max * 1e-3, t_max / std::log(x_max / (x_max - x_end)))
                                       : t_max * 1e-3;
  const double tau_max = std::max(t_max * 1e3, 10.0 * tau_min);
  double best_tau = tau_max, best = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= 120; ++k) {
    const double tau = tau_min * std::pow(tau_max / tau_min, k / 120.0);
    const double s = sse_at(m, p, x_max, tau);
    if (s < best) best = s, best_tau = tau;
  }
  double tau = best_tau;
  ceres::Problem problem;
  for (std::size_t i = 0; i < m.time.size(); ++i)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<TauResidual, 1, 1>(
                                 new TauResidual{&p, m.time[i], m.dh_h0[i], x_max}),
                             nullptr, &tau);
  problem.SetParameterLowerBound(&tau, 0, tau_min);
  problem.SetParameterUpperBound(&tau, 0, tau_max);
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.logging_type = ceres::SILENT;
  options.max_num_iterations = 200;
  options.function_tolerance = 1e-15;
  options.parameter_tolerance = 1e-14;
  options.gradient_tolerance = 1e-16;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  if (!summary.IsSolutionUsable())
    throw NumericalError(fmt::format("fitting τ to {} failed: {}", m.file, summary.message));
  if (tau >= tau_max * (1.0 - 1e-9))
    throw NumericalError(fmt::format(
        "τ cannot be identified from {}: the best fit is the longest τ searched ({:.3g} s, 1000 times the last "
        "measured time), which maps every measured time to x ≈ 0. The measured curve does not follow the "
        "prediction's shape (e.g. it falls where the prediction rises); check the files or give τ with --tau-h (hours).",
        m.file, tau_max));
  double se = std::numeric_limits<double>::quiet_NaN();
  ceres::Covariance::Options cov_options;
  cov_options.algorithm_type = ceres::DENSE_SVD;
  ceres::Covariance covariance(cov_options);
  std::vector<std::pair<const double*, const double*>> blocks{{&tau, &tau}};
  if (m.time.size() > 1 && covariance.Compute(blocks, &problem)) {
    double var = 0.0;
    covariance.GetCovarianceBlock(&tau, &tau, &var);
    const double sigma2 = 2.0 * summary.final_cost / static_cast<double>(m.time.size() - 1);
    se = std::sqrt(var * sigma2);
  }
  check_tau_identified(m, tau, se);
  return {tau, se};
}

}  // namespace

namespace {

// The axis must increase from row to row: a repeated or out-of-order time or
// x is refused, never sorted (the rows would no longer match the file).
void check_increasing(const io::Table& t, std::size_t r, const io::ResolvedColumn& c, const std::vector<double>& axis) {
  if (axis.size() < 2 || axis.back() > axis[axis.size() - 2]) return;
  const auto cell = [&](std::size_t row) { return t.rows[row][static_cast<std::size_t>(c.index)]; };
  throw InputError(t.at(r, c.index),
                   fmt::format("{} '{}' is {} '{}' at line {}: a measured curve's {} must increase from row to row "
                               "(no repeated or out-of-order points)",
                               c.header, cell(r), axis.back() == axis[axis.size() - 2] ? "equal to" : "before",
                               cell(r - 1), t.row_line[r - 1], c.header));
}

// The height column: Δh/h0 itself, or a height, settlement or swell reading; exactly one.
struct HeightColumn {
  io::ResolvedColumn column;
  const io::Role* role = nullptr;
};

HeightColumn height_column(const io::Table& t, const std::vector<io::ResolvedColumn>& cols) {
  const io::Role* roles[] = {&kDhH0, &kHeight, &kSettlement, &kSwell};
  HeightColumn h;
  for (std::size_t i = 0; i < 4; ++i) {
    if (!cols[2 + i].present()) continue;
    if (h.role != nullptr)
      throw InputError(Location{t.file, t.header_line, cols[2 + i].index + 1L, cols[2 + i].header},
                       fmt::format("both '{}' and '{}' give the sample's height change: keep one", h.column.header,
                                   cols[2 + i].header));
    h = {cols[2 + i], roles[i]};
  }
  if (h.role == nullptr) {  // the io layer's refusal of a missing column, naming the names row found
    io::Role required = kDhH0;
    required.required = true;
    io::Table copy = t;
    io::resolve_columns(copy, {required}, {});
    throw InputError(Location{t.file, t.header_line, 0, ""}, "no column for the relative height change dh/h0");
  }
  return h;
}

// Δh/h0 of every reading from a height, settlement or swell column: h0 (or
// the reading's origin) is the reading of row `start`, the swelling start's.
std::vector<double> dh_h0_of(const io::Table& t, const HeightColumn& h, std::size_t start, const LoggerOptions& lo) {
  std::vector<double> v;
  for (std::size_t r = 0; r < t.rows.size(); ++r) v.push_back(t.number(r, h.column.index) * h.column.to_si);
  if (h.role == &kDhH0) return v;
  const double origin = v[start];
  const double h0 = h.role == &kHeight ? origin : lo.h0;
  const Location where{t.file, t.header_line, h.column.index + 1L, h.column.header};
  if (!(h0 > 0.0))
    throw InputError(where, h.role == &kHeight
                                ? fmt::format("the height at the swelling start is {} m: it must be positive", h0)
                                : fmt::format("a {} reading needs the sample height h0 at the swelling start "
                                              "(--h0-mm)", h.column.header));
  const double sign = h.role == &kSettlement ? -1.0 : 1.0;
  for (double& x : v) x = sign * (x - origin) / h0;
  return v;
}

// Seconds since the first stamp of a clock column, row by row. Every cell must be an ISO 8601
// date-time, all with a zone or all without.
std::vector<double> clock_axis(const io::Table& t, const io::ResolvedColumn& c) {
  std::vector<double> v;
  std::optional<io::ClockStamp> first;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const std::string& cell = t.rows[r][static_cast<std::size_t>(c.index)];
    const auto stamp = io::parse_clock_stamp(cell);
    if (!stamp)
      throw InputError(t.at(r, c.index),
                       fmt::format("'{}' is not a clock stamp: expected an ISO 8601 date-time such as "
                                   "2026-03-01T10:15:30 (a space for the T; seconds, a fraction, Z or an offset "
                                   "+02:00 optional)",
                                   cell));
    if (first && stamp->zoned != first->zoned)
      throw InputError(t.at(r, c.index),
                       fmt::format("clock stamp '{}' {} a zone where the first, '{}' at line {}, {}: stamps with and "
                                   "without a zone cannot be told apart in time; write all of them one way",
                                   cell, stamp->zoned ? "has" : "has no", t.rows[0][static_cast<std::size_t>(c.index)],
                                   t.row_line[0], first->zoned ? "has one" : "has none"));
    if (!first) first = stamp;
    v.push_back(io::seconds_between(*first, *stamp));
  }
  return v;
}

// The axis values in SI, row by row: x or elapsed time, each >= 0; or seconds since the first clock stamp.
std::vector<double> axis_values(const io::Table& t, const io::ResolvedColumn& c, bool clock) {
  if (clock) return clock_axis(t, c);
  std::vector<double> v;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    v.push_back(t.number(r, c.index) * c.to_si);
    if (v.back() < 0.0)
      throw InputError(t.at(r, c.index),
                       fmt::format("{} must be >= 0, got {}", c.header, t.rows[r][static_cast<std::size_t>(c.index)]));
  }
  return v;
}

// The swelling start on the axis: t0 (s), or the clock stamp given, as seconds since the first stamp.
double swelling_start(const io::Table& t, const io::ResolvedColumn& c, bool clock, const LoggerOptions& lo) {
  if (lo.t0_stamp.empty()) return lo.t0;
  const Location where{t.file, t.header_line, c.index + 1L, c.header};
  if (!clock) throw InputError(where, "a swelling start given as a clock stamp needs a clock column, not " + c.header);
  const auto t0 = io::parse_clock_stamp(lo.t0_stamp);
  const auto first = io::parse_clock_stamp(t.rows[0][static_cast<std::size_t>(c.index)]);
  if (!t0) throw InputError(fmt::format("the swelling start '{}' is not an ISO 8601 date-time", lo.t0_stamp));
  if (t0->zoned != first->zoned)
    throw InputError(where, fmt::format("the swelling start '{}' {} a zone and the file's stamps {}", lo.t0_stamp,
                                        t0->zoned ? "has" : "has no", first->zoned ? "have one" : "have none"));
  const double s = io::seconds_between(*first, *t0);
  if (s < 0.0)
    throw InputError(where, fmt::format("the swelling start '{}' is before the first reading ('{}' at line {})",
                                        lo.t0_stamp, t.rows[0][static_cast<std::size_t>(c.index)], t.row_line[0]));
  return s;
}

MeasuredCurve measured_from(io::Table& t, const io::ReadOptions& input, const LoggerOptions& lo) {
  const auto cols = io::resolve_columns(t, {kMeasuredX, kTime, kDhH0, kHeight, kSettlement, kSwell, kClock},
                                        input.columns);
  const io::ResolvedColumn &cx = cols[0], &ct = cols[1], &cc = cols[6];
  const HeightColumn hc = height_column(t, cols);
  const int axes = int{cx.present()} + int{ct.present()} + int{cc.present()};
  if (axes != 1) {
    std::string given;
    for (const auto* a : {&cx, &ct, &cc})
      if (a->present()) given += fmt::format("{}'{}'", given.empty() ? "" : " and ", a->header);
    throw InputError(Location{t.file, t.header_line, 0, ""},
                     axes > 1 ? fmt::format("more than one axis is given ({}): keep one", given)
                              : "an x axis is required: a column x (fraction), a time column (" + io::describe(kTime) +
                                    ") or clock stamps (" + io::describe(kClock) + ")");
  }
  MeasuredCurve m;
  m.file = t.file;
  m.has_time = !cx.present();
  if (!m.has_time && (lo.t0 != 0.0 || !lo.t0_stamp.empty()))
    throw InputError(Location{t.file, t.header_line, cx.index + 1L, cx.header},
                     "a swelling start t0 (--t0-h, --t0-at) needs a time axis, not x");
  const auto& c = ct.present() ? ct : cc.present() ? cc : cx;
  const std::vector<double> values = axis_values(t, c, cc.present());
  const double t0 = swelling_start(t, c, cc.present(), lo);
  std::vector<double> axis;
  std::size_t start = t.rows.size();
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    axis.push_back(values[r]);
    check_increasing(t, r, c, axis);
    if (start == t.rows.size() && (!m.has_time || values[r] >= t0 * (1.0 - 1e-12))) start = r;
  }
  if (start == t.rows.size())
    throw InputError(Location{t.file, t.row_line.back(), c.index + 1L, c.header},
                     fmt::format("every reading is before the swelling start t0 = {:g} h", t0 / 3600.0));
  // h0 is the reading at t0; without one there, the last reading before it.
  const bool at_t0 = !m.has_time || std::abs(axis[start] - t0) <= 1e-12 * std::max(1.0, t0);
  const std::vector<double> dh = dh_h0_of(t, hc, at_t0 || start == 0 ? start : start - 1, lo);
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const double a = m.has_time && t0 != 0.0 ? axis[r] - t0 : axis[r];
    if (r < start) {
      m.before_time.push_back(a), m.before_dh_h0.push_back(dh[r]), m.before_line.push_back(t.row_line[r]);
      continue;
    }
    (m.has_time ? m.time : m.x).push_back(r == start && m.has_time ? std::max(0.0, a) : a);
    m.dh_h0.push_back(dh[r]);
    m.line.push_back(t.row_line[r]);
  }
  if (m.dh_h0.size() < 2)
    throw InputError(Location{t.file, t.row_line.front(), 0, ""}, "a measured curve needs at least 2 points");
  return m;
}

}  // namespace

std::vector<std::string> measured_column_roles() {
  return {kMeasuredX.key, kTime.key, kDhH0.key, kHeight.key, kSettlement.key, kSwell.key, kClock.key};
}

MeasuredCurve parse_measured_curve(std::string_view text, const std::string& name, const io::ReadOptions& input,
                                   const LoggerOptions& logger) {
  io::check_mapping_roles(input.columns, {kMeasuredX, kTime, kDhH0, kHeight, kSettlement, kSwell, kClock});
  if (!(logger.t0 >= 0.0) || !std::isfinite(logger.t0) || !(logger.h0 >= 0.0) || !std::isfinite(logger.h0))
    throw InputError(fmt::format("t0 = {} s and h0 = {} m must be finite and >= 0", logger.t0, logger.h0));
  io::Table t = io::parse_csv(text, name, input, kExpectedMeasured);
  return measured_from(t, input, logger);
}

MeasuredCurve read_measured_curve(const std::string& path, const io::ReadOptions& input, const LoggerOptions& logger) {
  return parse_measured_curve(io::read_input_file(path, "measured curve CSV"), path, input, logger);
}

PredictedCurve make_predicted_curve(std::vector<double> x, std::vector<double> dh_h0, std::string name) {
  if (x.size() != dh_h0.size() || x.size() < 2)
    throw InputError(fmt::format("{}: a predicted curve needs at least 2 (x, dh_h0) points", name));
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(dh_h0[i]))
      throw InputError(fmt::format("{}: point {} is not finite", name, i + 1));
    if (i > 0 && x[i] < x[i - 1])
      throw InputError(fmt::format("{}: x must not decrease (point {}: {} after {})", name, i + 1, x[i], x[i - 1]));
  }
  // Collapse runs of equal x (e.g. the equilibrium points at x = 0) to their last value.
  PredictedCurve c;
  c.file = std::move(name);
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!c.x.empty() && x[i] == c.x.back()) {
      c.dh_h0.back() = dh_h0[i];
      continue;
    }
    c.x.push_back(x[i]);
    c.dh_h0.push_back(dh_h0[i]);
  }
  if (c.x.size() < 2) throw InputError(fmt::format("{}: the predicted curve spans a single x", c.file));
  return c;
}

PredictedCurve read_predicted_curve(const std::string& path) {
  const io::Table t = io::read_csv(path, {}, "predicted curve CSV");
  const int cx = t.column("x"), cd = t.column("dh_h0");
  if (cx < 0 || cd < 0)
    throw InputError(Location{path, t.header_line, 0, ""},
                     fmt::format("a predicted curve needs the columns x and dh_h0 (swelldem simulate's curve.csv); "
                                 "missing: {}",
                                 cx < 0 ? "x" : "dh_h0"));
  std::vector<double> x, y;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    x.push_back(t.number(r, cx));
    y.push_back(t.number(r, cd));
    if (r > 0 && x.back() < x[x.size() - 2])
      throw InputError(t.at(r, cx), "x must not decrease along a predicted curve");
  }
  return make_predicted_curve(std::move(x), std::move(y), path);
}

std::optional<double> interpolate(const PredictedCurve& c, double x) {
  if (!(x >= c.x.front() && x <= c.x.back())) return std::nullopt;
  const auto it = std::upper_bound(c.x.begin(), c.x.end(), x);
  if (it == c.x.end()) return c.dh_h0.back();
  const auto i = static_cast<std::size_t>(it - c.x.begin());
  const double w = (x - c.x[i - 1]) / (c.x[i] - c.x[i - 1]);
  return c.dh_h0[i - 1] + w * (c.dh_h0[i] - c.dh_h0[i - 1]);
}

CompareResult compare(const MeasuredCurve& m, const PredictedCurve& p, const CompareOptions& options) {
  CompareResult res;
  res.has_time = m.has_time;
  res.x_max = options.x_max;
  res.before_time = m.before_time;
  res.before_measured = m.before_dh_h0;
  std::vector<double> xs = m.x;
  if (m.has_time) {
    if (!(options.x_max > 0.0) || !std::isfinite(options.x_max))
      throw InputError(fmt::format("x_max = {} cannot map a time axis with eq. 3: it must be a finite number > 0",
                                   options.x_max));
    if (options.tau && (!(*options.tau > 0.0) || !std::isfinite(*options.tau)))
      throw InputError(fmt::format("τ = {} s: it must be a finite number > 0", *options.tau));
    if (options.tau) {
      res.tau = *options.tau;
    } else {
      std::tie(res.tau, res.tau_se) = fit_tau(m, p, options.x_max);
      res.tau_fitted = true;
    }
    const GrowthLaw growth(options.x_max, res.tau);
    xs.clear();
    for (double t : m.time) xs.push_back(growth.x(t));  // eq. 3
  }
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const auto pred = interpolate(p, xs[i]);
    if (!pred) {
      res.excluded.push_back({m.line[i], xs[i],
                              fmt::format("x = {:.6g} outside the predicted range [{:.6g}, {:.6g}]", xs[i],
                                          p.x.front(), p.x.back())});
      continue;
    }
    const double t = m.has_time ? m.time[i] : std::numeric_limits<double>::quiet_NaN();
    res.points.push_back({m.line[i], t, xs[i], m.dh_h0[i], *pred, *pred - m.dh_h0[i]});
  }
  const auto n = static_cast<double>(res.points.size());
  if (res.points.size() < 2)
    throw InputError(fmt::format("{}: only {} measured point(s) fall inside the predicted x range [{:.6g}, {:.6g}]",
                                 m.file, res.points.size(), p.x.front(), p.x.back()));
  double mean_measured = 0.0;
  for (const auto& q : res.points) {
    res.bias += q.residual;
    res.mae += std::abs(q.residual);
    res.rmse += q.residual * q.residual;
    res.max_abs = std::max(res.max_abs, std::abs(q.residual));
    mean_measured += q.measured;
  }
  mean_measured /= n;
  double ss_tot = 0.0, ss_measured = 0.0;
  for (const auto& q : res.points) {
    ss_tot += (q.measured - mean_measured) * (q.measured - mean_measured);
    ss_measured += q.measured * q.measured;
  }
  // A curve flat to rounding (its spread below 1e-24 of its square) has no spread to explain: R2 undefined.
  const bool flat = !(ss_tot > 1e-24 * ss_measured);
  res.r2 = flat ? std::numeric_limits<double>::quiet_NaN() : 1.0 - res.rmse / ss_tot;
  res.bias /= n;
  res.mae /= n;
  res.rmse = std::sqrt(res.rmse / n);
  return res;
}

}  // namespace swelldem
