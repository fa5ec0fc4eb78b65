// Tests for include/swelldem/compare/compare.hpp: residual metrics, the time axis
// mapped with eq. 3 (τ given and fitted), no extrapolation, strict files.
#include "swelldem/compare/compare.hpp"

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"
#include "support/files.hpp"
#include "support/refusal.hpp"
#include "swelldem/error.hpp"
#include "swelldem/material.hpp"
#include "swelldem/report/compare_report.hpp"

namespace swelldem {
namespace {

// A smooth dilation-then-compaction curve shaped like the DEM's, on [0, 0.49].
PredictedCurve reference_prediction() {
  std::vector<double> x, y;
  for (int i = 0; i <= 490; ++i) {
    const double xi = 0.001 * i;
    x.push_back(xi);
    y.push_back(0.3 * xi - 1.1 * xi * xi * xi);
  }
  return make_predicted_curve(x, y);
}

MeasuredCurve measured_on_x(const PredictedCurve& p, double offset, double x_hi = 0.48) {
  MeasuredCurve m;
  m.file = "mem";
  for (int i = 0; i <= 40; ++i) {
    const double x = x_hi * i / 40.0 + 0.0003;
    m.x.push_back(x);
    m.dh_h0.push_back(*interpolate(p, x) + offset);
    m.line.push_back(i + 2);
  }
  return m;
}

TEST(Compare, IdenticalCurvesGiveZeroResiduals) {
  const auto p = reference_prediction();
  const auto r = compare(measured_on_x(p, 0.0), p, {});
  EXPECT_EQ(r.points.size(), 41u);
  EXPECT_EQ(r.rmse, 0.0);
  EXPECT_EQ(r.max_abs, 0.0);
  EXPECT_EQ(r.bias, 0.0);
  EXPECT_DOUBLE_EQ(r.r2, 1.0);
}

// A flat measured curve has no spread: R2 is undefined, said in words, never printed as nan.
TEST(Compare, AFlatMeasuredCurveHasNoR2) {
  const auto p = reference_prediction();
  MeasuredCurve m;
  m.file = "flat.csv";
  for (int i = 0; i <= 10; ++i) {
    m.x.push_back(0.04 * i + 0.001);
    m.dh_h0.push_back(0.02);
    m.line.push_back(i + 2);
  }
  const auto r = compare(m, p, {});
  EXPECT_FALSE(std::isfinite(r.r2));
  const std::string text = report::compare_text(r);
  EXPECT_NE(text.find("R2     undefined (the measured curve is flat)"), std::string::npos) << text;
  EXPECT_EQ(text.find("nan"), std::string::npos) << text;
  EXPECT_TRUE(report::to_json(r)["r2"].is_null());
}

TEST(Compare, KnownOffsetGivesThatBias) {
  const auto p = reference_prediction();
  const auto r = compare(measured_on_x(p, 0.0125), p, {});
  // residual = predicted - measured = -offset everywhere
  EXPECT_NEAR(r.bias, -0.0125, 1e-15);
  EXPECT_NEAR(r.rmse, 0.0125, 1e-15);
  EXPECT_NEAR(r.mae, 0.0125, 1e-15);
  EXPECT_NEAR(r.max_abs, 0.0125, 1e-15);
  EXPECT_LT(r.r2, 1.0);
}

TEST(Compare, InterpolatesLinearlyBetweenPredictedPoints) {
  const auto p = make_predicted_curve({0.0, 0.1, 0.3}, {0.0, 0.01, -0.03});
  EXPECT_NEAR(*interpolate(p, 0.05), 0.005, 1e-16);
  EXPECT_NEAR(*interpolate(p, 0.2), -0.01, 1e-16);
  EXPECT_DOUBLE_EQ(*interpolate(p, 0.3), -0.03);
  EXPECT_FALSE(interpolate(p, 0.3000001).has_value());
  EXPECT_FALSE(interpolate(p, -1e-9).has_value());
}

TEST(Compare, PointsOutsideThePredictedRangeAreReportedNotExtrapolated) {
  const auto p = reference_prediction();
  auto m = measured_on_x(p, 0.0);
  m.x.push_back(0.495);  // beyond the predicted 0.49
  m.dh_h0.push_back(99.0);
  m.line.push_back(77);
  const auto r = compare(m, p, {});
  ASSERT_EQ(r.excluded.size(), 1u);
  EXPECT_EQ(r.excluded[0].line, 77);
  EXPECT_EQ(r.points.size(), 41u);
  EXPECT_EQ(r.max_abs, 0.0);  // the 99 never entered a metric
}

TEST(Compare, TimeAxisWithGivenTauUsesEq3) {
  const auto p = reference_prediction();
  const GrowthLaw g(0.5, 7200.0);
  MeasuredCurve m;
  m.file = "mem";
  m.has_time = true;
  for (int i = 1; i <= 30; ++i) {
    const double t = 600.0 * i;
    m.time.push_back(t);
    m.dh_h0.push_back(*interpolate(p, g.x(t)));
    m.line.push_back(i + 1);
  }
  CompareOptions o;
  o.tau = 7200.0;
  const auto r = compare(m, p, o);
  EXPECT_FALSE(r.tau_fitted);
  EXPECT_LT(r.max_abs, 1e-15);
  EXPECT_NEAR(r.points[3].x, g.x(2400.0), 1e-15);
}

TEST(Compare, FittedTauRecoversTheTauThatBuiltTheTimeAxis) {
  const auto p = reference_prediction();
  for (double tau_true : {1800.0, 7200.0, 30000.0}) {
    const GrowthLaw g(0.5, tau_true);
    MeasuredCurve m;
    m.file = "mem";
    m.has_time = true;
    for (int i = 1; i <= 50; ++i) {
      const double t = g.t_of_x(0.48 * i / 50.0);  // x from 0.0096 to 0.48, within the prediction
      m.time.push_back(t);
      m.dh_h0.push_back(*interpolate(p, g.x(t)));
      m.line.push_back(i + 1);
    }
    const auto r = compare(m, p, {});
    EXPECT_TRUE(r.tau_fitted);
    EXPECT_NEAR(r.tau, tau_true, 1e-6 * tau_true) << "tau_true = " << tau_true;
    EXPECT_LT(r.rmse, 1e-7);  // consistent with the τ error bound times the curve slope
  }
}

TEST(Compare, FittedTauKeepsEveryMeasuredTimeInsideThePrediction) {
  // The measured curve runs to x = 0.497 at the true τ, beyond the predicted
  // 0.49, and disagrees with the prediction after x = 0.35. The fit may not
  // shorten τ so far that the disagreeing points fall out of the comparison.
  const auto p = reference_prediction();
  const GrowthLaw g(0.5, 7200.0);
  MeasuredCurve m;
  m.file = "mem";
  m.has_time = true;
  for (int i = 1; i <= 40; ++i) {
    const double t = g.t_of_x(0.497 * i / 40.0);
    const double x = g.x(t);
    m.time.push_back(t);
    // Late points sit at the prediction's end value: mapping them past the
    // prediction (and holding its end value) would make them agree.
    m.dh_h0.push_back(x < 0.35 ? *interpolate(p, x) : *interpolate(p, 0.49));
    m.line.push_back(i + 1);
  }
  const auto r = compare(m, p, {});
  EXPECT_TRUE(r.excluded.empty());
  EXPECT_EQ(r.points.size(), 40u);
  const double t_max = m.time.back();
  EXPECT_GE(r.tau, t_max / std::log(0.5 / (0.5 - 0.49)) * (1 - 1e-12));
  EXPECT_LE(r.points.back().x, 0.49 + 1e-12);
}

TEST(Compare, UnidentifiableTauIsANumericalFailure) {
  // The measurement falls where the prediction rises: the best τ maps every time to x ≈ 0 (it was
  // reported as τ = 1.8e7 s with se 6.7e9 s).
  const auto p = make_predicted_curve({0.0, 0.1, 0.2, 0.3, 0.4, 0.5}, {0.0, 0.01, 0.02, 0.03, 0.04, 0.05});
  MeasuredCurve m;
  m.file = "falling.csv";
  m.has_time = true;
  for (int i = 1; i <= 5; ++i) {
    m.time.push_back(3600.0 * i);
    m.dh_h0.push_back(-0.01 * (i - 1));
    m.line.push_back(i + 1);
  }
  try {
    compare(m, p, {});
    FAIL() << "an unidentifiable tau was reported";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("τ cannot be identified from falling.csv"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--tau-h"), std::string::npos) << e.what();  // an option compare has
  }
  // With τ given there is nothing to identify.
  CompareOptions given;
  given.tau = 7200.0;
  EXPECT_EQ(compare(m, p, given).points.size(), 5u);
}

TEST(Compare, ATimeAxisNeedsAFinitePositiveTauAndXMax) {
  const auto p = reference_prediction();
  MeasuredCurve m;
  m.file = "mem";
  m.has_time = true;
  m.time = {3600.0, 7200.0};
  m.dh_h0 = {0.01, 0.02};
  m.line = {2, 3};
  for (double tau : {0.0, -1.0, std::nan(""), HUGE_VAL}) {
    CompareOptions o;
    o.tau = tau;
    EXPECT_THROW(compare(m, p, o), InputError) << "tau = " << tau;
  }
  for (double x_max : {0.0, -0.5, std::nan(""), HUGE_VAL}) {
    CompareOptions o;
    o.tau = 7200.0;
    o.x_max = x_max;
    EXPECT_THROW(compare(m, p, o), InputError) << "x_max = " << x_max;
  }
}

// Bad files: every refusal names the file, line and column.
std::string write_file(const std::string& name, const std::string& text) {
  const auto dir = test::scratch_dir("compare_" + name);
  const auto path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

// Writes `text` as `name`, expects its reading refused with a message naming the file and holding
// every fragment.
void expect_refused(const std::string& name, const std::string& text, std::initializer_list<const char*> fragments) {
  const auto path = write_file(name, text);
  std::vector<std::string> expected{path};
  expected.insert(expected.end(), fragments.begin(), fragments.end());
  SCOPED_TRACE(name);
  test::expect_refusal([&] { read_measured_curve(path); }, expected);
}

TEST(MeasuredCurve, ReadsPercentAndHours) {
  const auto path = write_file("ok.csv", "time_h,dh_h0_percent,comment\n0.5,1.5,a\n2,-3,b\n");
  const auto m = read_measured_curve(path);
  ASSERT_TRUE(m.has_time);
  EXPECT_DOUBLE_EQ(m.time[1], 7200.0);
  EXPECT_DOUBLE_EQ(m.dh_h0[0], 0.015);
  EXPECT_DOUBLE_EQ(m.dh_h0[1], -0.03);
}

TEST(MeasuredCurve, RefusesBadFilesWithLineAndColumn) {
  expect_refused("nonnum.csv", "x,dh_h0\n0.1,0.01\n0.2,abc\n", {":3:2", "dh_h0", "not a number"});
  expect_refused("nan.csv", "x,dh_h0\n0.1,nan\n", {":2:2", "NaN"});
  expect_refused("neg.csv", "time_s,dh_h0\n-5,0.01\n1,0\n", {":2:1", "time_s", ">= 0"});
  expect_refused("unit.csv", "time_days,dh_h0\n1,0.01\n2,0\n", {":1:1", "time_days", "'days'", "s, min or h"});
  expect_refused("noaxis.csv", "dh_h0,other\n0.01,1\n0.02,2\n", {":1", "x axis is required"});
  expect_refused("both.csv", "x,time_s,dh_h0\n0.1,1,0.01\n0.2,2,0\n", {":1", "keep one"});
  expect_refused("short.csv", "x,dh_h0\n0.1,0.01\n0.2\n", {":3:2", "short"});
  expect_refused("nody.csv", "x,height\n0.1,0.01\n0.2,0\n", {":1", "no column for the relative height change", "dh_h0",
                                                            "'x', 'height'"});
  expect_refused("empty.csv", "", {"empty"});
}

TEST(MeasuredCurve, RefusesRepeatedAndOutOfOrderPointsNeverSorting) {
  expect_refused("dup.csv", "time_h,dh_h0\n1,0.01\n2,0.02\n2,0.03\n3,0.04\n",
                 {":4:1 (column 'time_h')", "'2' is equal to '2' at line 3", "must increase"});
  expect_refused("order.csv", "x,dh_h0\n0.1,0.01\n0.3,0.02\n0.2,0.03\n", {":4:1", "'0.2' is before '0.3' at line 3"});
  // The same time written in two units of one column is caught after conversion.
  expect_refused("conv.csv", "Time (min);dh_h0\n60;0\n60,0;0,1\n", {":3:1", "equal to"});
}

TEST(MeasuredCurve, ReadsLabHeadersSemicolonsAndDecimalCommas) {
  const auto a = parse_measured_curve("Versuch;\xC3\x96" "dometer, F = 0,5 N\nTime (h);\xCE\x94h/h0 [%]\n0,5;1,5\n2;-3\n", "a.csv");
  const auto b = parse_measured_curve("time\tdh/h0\n(h)\t(%)\n0.5\t1.5\n2\t-3\n", "b.tsv");
  const auto c = parse_measured_curve("Zeit [h],Hoehe\n0.5,0.015\n2,-0.03\n", "c.csv",
                                      {0, 0, 0, {{"time", "Zeit", ""}, {"dh_h0", "Hoehe", ""}}});
  for (const auto* m : {&a, &b, &c}) {
    ASSERT_TRUE(m->has_time) << m->file;
    EXPECT_DOUBLE_EQ(m->time[1], 7200.0) << m->file;
    EXPECT_DOUBLE_EQ(m->dh_h0[0], 0.015) << m->file;
    EXPECT_DOUBLE_EQ(m->dh_h0[1], -0.03) << m->file;
  }
  EXPECT_EQ(a.line[0], 3);
  EXPECT_EQ(b.line[0], 3);
}

TEST(MeasuredCurve, ShippedSemicolonSampleIsTheShippedCurve) {
  const auto de = read_measured_curve(SWELLDEM_SOURCE_DIR "/data/oedometer/measured_F0.5N_de.csv");
  const auto ref = read_measured_curve(SWELLDEM_SOURCE_DIR "/data/oedometer/measured_F0.5N.csv");
  EXPECT_EQ(de.time, ref.time);
  EXPECT_EQ(de.dh_h0, ref.dh_h0);
  ASSERT_EQ(de.line.size(), ref.line.size());
  EXPECT_EQ(de.line.front(), ref.line.front() + 1);  // one metadata line above the names
}

TEST(MeasuredCurve, RefusesADirectoryAndUnknownMappings) {
  try {
    read_measured_curve(SWELLDEM_SOURCE_DIR "/data");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open the measured curve CSV: it is a directory"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(parse_measured_curve("x,dh_h0\n0,0\n1,1\n", "m.csv", {0, 0, 0, {{"force", "F", ""}}}), InputError);
}

TEST(CliCompare, JsonKeysAndFiles) {
  const auto dir = test::scratch_dir("cli_compare");
  {
    std::ofstream pred(dir / "curve.csv");
    pred << "step,t,x,h,dh_h0\n";
    for (int i = 0; i <= 100; ++i) pred << i << "," << i << "," << 0.0049 * i << ",1," << 0.01 * std::sin(0.05 * i) << "\n";
    std::ofstream meas(dir / "measured.csv");
    meas << "x,dh_h0\n";
    for (int i = 0; i <= 12; ++i) meas << 0.04 * i << "," << 0.01 * std::sin(0.05 * i / 0.49 * 0.04 * 100 / 4.0) << "\n";
  }
  const auto out = dir / "out";
  const auto r = test::run_cli("compare --json --measured " + (dir / "measured.csv").string() + " --predicted " +
                               (dir / "curve.csv").string() + " --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"rmse", "mae", "max_abs", "bias", "r2", "n_points"}) EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["n_points"], 13);
  EXPECT_TRUE(std::filesystem::exists(out / "residuals.csv"));
  EXPECT_TRUE(std::filesystem::exists(out / "compare.png"));
  const auto bad = test::run_cli("compare --measured " + (dir / "nothere.csv").string() + " --predicted " +
                                 (dir / "curve.csv").string() + " --out " + (dir / "out2").string());
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.out.find("the file does not exist"), std::string::npos) << bad.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "out2"));
}

}  // namespace
}  // namespace swelldem

namespace swelldem {
namespace {

// The shipped measured curve's shape, as Δh/h0 in % against hours, and the
// same readings as an oedometer logger writes them: elapsed minutes, the
// sample height in mm (h0 = 20 mm at the swelling start), 90 min of readings
// under load before the humidity is switched on, ';' and decimal commas.
LoggerOptions logger_t0(double t0_s) {
  LoggerOptions o;
  o.t0 = t0_s;
  return o;
}
LoggerOptions logger_h0(double h0_m) {
  LoggerOptions o;
  o.h0 = h0_m;
  return o;
}
LoggerOptions logger_at(const std::string& stamp) {
  LoggerOptions o;
  o.t0_stamp = stamp;
  return o;
}

struct TwoFiles {
  std::string dh, logger;
};

TwoFiles same_curve_twice() {
  TwoFiles f;
  f.dh = "time_h,dh_h0_percent\n";
  f.logger = "Oedometer logger;cell 3\nZeit (min);Height (mm)\n";
  const double t0_min = 90.0, h0_mm = 20.0;
  for (int i = 0; i < 6; ++i)  // under load before the swelling start: settles a little
    f.logger += fmt::format("{};{}\n", 15 * i, fmt::format("{:.6f}", h0_mm + 0.002 * (6 - i)));
  for (int i = 0; i <= 40; ++i) {
    const double t_h = 0.25 * i;
    const double shape = 2.0 * (1.0 - std::exp(-t_h / 3.0)) - 0.3 * t_h / 10.0;  // %
    const double dh = std::round(shape * 1e6) / 1e6;  // as the Δh/h0 file holds it
    f.dh += fmt::format("{},{:.6f}\n", t_h, dh);
    f.logger += fmt::format("{};{:.8f}\n", t0_min + 60.0 * t_h, h0_mm * (1.0 + dh / 100.0));
  }
  for (char& c : f.logger)
    if (c == '.') c = ',';
  f.logger.replace(f.logger.find("Zeit (min)"), 10, "Time (min)");
  return f;
}

TEST(CompareLogger, AHeightLoggerFileComparesAsItsDhH0Curve) {
  const TwoFiles f = same_curve_twice();
  const MeasuredCurve a = parse_measured_curve(f.dh, "dh.csv");
  const MeasuredCurve b = parse_measured_curve(f.logger, "logger.csv", {}, logger_t0(90.0 * 60.0));
  ASSERT_EQ(a.dh_h0.size(), b.dh_h0.size());
  EXPECT_EQ(b.before_time.size(), 6u);  // the readings under load before t0, kept apart
  for (std::size_t i = 0; i < a.dh_h0.size(); ++i) {
    EXPECT_NEAR(a.time[i], b.time[i], 1e-9);
    EXPECT_NEAR(a.dh_h0[i], b.dh_h0[i], 1e-9);
  }
  const PredictedCurve p = reference_prediction();
  CompareOptions o;
  const CompareResult ra = compare(a, p, o), rb = compare(b, p, o);
  EXPECT_NEAR(ra.tau, rb.tau, 1e-6 * ra.tau);
  EXPECT_NEAR(ra.rmse, rb.rmse, 1e-9);
  EXPECT_NEAR(ra.bias, rb.bias, 1e-9);
  EXPECT_NEAR(ra.max_abs, rb.max_abs, 1e-9);
  EXPECT_EQ(ra.points.size(), rb.points.size());
  EXPECT_EQ(ra.excluded.size(), rb.excluded.size());
}

TEST(CompareLogger, SettlementNeedsH0AndCountsShorteningAsNegative) {
  const std::string s = "time_min,settlement_mm\n0,0\n60,-0.1\n120,-0.2\n";
  EXPECT_THROW(parse_measured_curve(s, "s.csv"), InputError);  // no h0
  const MeasuredCurve m = parse_measured_curve(s, "s.csv", {}, logger_h0(20e-3));
  EXPECT_NEAR(m.dh_h0[2], 0.2 / 20.0, 1e-15);  // a negative settlement is swelling
  EXPECT_NEAR(m.time[1], 3600.0, 1e-12);
}

}  // namespace
}  // namespace swelldem

namespace swelldem {
namespace {

// The minutes logger of same_curve_twice() with clock stamps instead of its elapsed minutes: the
// first reading at `start_h` o'clock on 2026-03-01 (rolling into the next days), `zone` appended,
// ' ' or 'T' between date and time.
std::string with_clock_stamps(const std::string& minutes_logger, int start_h, const std::string& zone, char sep) {
  std::string out, line;
  std::istringstream in(minutes_logger);
  int row = 0;
  while (std::getline(in, line)) {
    if (++row == 2) {
      out += "Date/Time;Height (mm)\n";
      continue;
    }
    const auto semi = line.find(';');
    if (row < 3 || semi == std::string::npos) {
      out += line + "\n";
      continue;
    }
    const long m = std::stol(line.substr(0, semi)) + 60L * start_h;  // whole minutes in this logger
    out += fmt::format("2026-03-{:02d}{}{:02d}:{:02d}:00{};{}\n", 1 + m / 1440, sep, m / 60 % 24, m % 60, zone,
                       line.substr(semi + 1));
  }
  return out;
}

void expect_same_comparison(const MeasuredCurve& a, const MeasuredCurve& b) {
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.dh_h0, b.dh_h0);
  EXPECT_EQ(a.before_time, b.before_time);
  EXPECT_EQ(a.before_dh_h0, b.before_dh_h0);
  const PredictedCurve p = reference_prediction();
  const CompareResult ra = compare(a, p, {}), rb = compare(b, p, {});
  EXPECT_EQ(ra.tau, rb.tau);
  EXPECT_EQ(ra.tau_se, rb.tau_se);
  EXPECT_EQ(ra.rmse, rb.rmse);
  EXPECT_EQ(ra.bias, rb.bias);
  EXPECT_EQ(ra.max_abs, rb.max_abs);
  EXPECT_EQ(report::residuals_csv(ra), report::residuals_csv(rb));
}

TEST(CompareLogger, ClockStampsCompareExactlyAsTheSameCurveInMinutes) {
  const std::string minutes = same_curve_twice().logger;
  const MeasuredCurve a = parse_measured_curve(minutes, "minutes.csv", {}, logger_t0(90.0 * 60.0));
  ASSERT_EQ(a.before_time.size(), 6u);
  // local stamps with a space; the swelling start as hours since the first stamp, or as a stamp
  const std::string local = with_clock_stamps(minutes, 6, "", ' ');
  ASSERT_NE(local.find("\n2026-03-01 06:00:00;20,012000\n"), std::string::npos) << local.substr(0, 200);
  expect_same_comparison(a, parse_measured_curve(local, "local.csv", {}, logger_t0(90.0 * 60.0)));
  expect_same_comparison(a, parse_measured_curve(local, "local.csv", {}, logger_at("2026-03-01T07:30")));
  // UTC offsets, through midnight: elapsed time is the same
  const std::string zoned = with_clock_stamps(minutes, 20, "+01:00", 'T');
  ASSERT_NE(zoned.find("2026-03-02T07:30:00+01:00"), std::string::npos);
  expect_same_comparison(a, parse_measured_curve(zoned, "zoned.csv", {}, logger_t0(5400.0)));
  expect_same_comparison(a, parse_measured_curve(zoned, "zoned.csv", {}, logger_at("2026-03-01T20:30Z")));
}

TEST(CompareLogger, MixedOrUnreadableClockStampsAreRefusedWithLineAndColumn) {
  const std::string head = "Logger;cell 1\nTimestamp;Height (mm)\n";
  expect_refused("mixed.csv", head + "2026-03-01T10:00;20\n2026-03-01T10:15Z;20,1\n2026-03-01T10:30;20,2\n",
                 {"mixed.csv:4:1", "'2026-03-01T10:15Z' has a zone", "line 3"});
  expect_refused("bad.csv", head + "2026-03-01T10:00;20\n2026-03-01T10:15:7;20,1\n",
                 {"bad.csv:4:1", "'2026-03-01T10:15:7' is not a clock stamp", "ISO 8601"});
  expect_refused("number.csv", head + "2026-03-01T10:00;20\n15;20,1\n", {"number.csv:4:1", "'15' is not a clock stamp"});
  expect_refused("day.csv", head + "2026-02-29T10:00;20\n2026-03-01T10:15;20,1\n",
                 {"day.csv:3:1", "'2026-02-29T10:00' is not a clock stamp"});  // 2026 is no leap year
  expect_refused("back.csv", head + "2026-03-01T10:00;20\n2026-03-01T09:59;20,1\n",
                 {"back.csv:4:1", "is before", "must increase"});
  expect_refused("two.csv", "time_min;timestamp;height_mm\n0;2026-03-01T10:00;20\n1;2026-03-01T10:01;20\n",
                 {"two.csv:1", "more than one axis", "keep one"});
  const std::string ok = head + "2026-03-01T10:00;20\n2026-03-01T10:15;20,1\n2026-03-01T10:30;20,2\n";
  test::expect_refusal([&] { parse_measured_curve(ok, "ok.csv", {}, logger_at("2026-03-01T09:00")); },
                       {"ok.csv:2:1", "before the first reading"});
  test::expect_refusal([&] { parse_measured_curve(ok, "ok.csv", {}, logger_at("2026-03-01T10:00Z")); },
                       {"ok.csv:2:1", "has a zone"});
  test::expect_refusal(
      [&] { parse_measured_curve("time_min,height_mm\n0,20\n1,20.1\n", "m.csv", {}, logger_at("2026-03-01T10:00")); },
      {"m.csv:1:1", "needs a clock column"});
}

}  // namespace
}  // namespace swelldem

namespace swelldem {
namespace {

// swelldem compare on one curve written three ways: Δh/h0 against hours, a logger in elapsed minutes
// with 90 min under load before t0, and that logger in clock stamps.
// The reference prediction as a curve.csv, and `swelldem compare` of dir/file against it (tau 3 h) into dir/file.out.
void write_reference_prediction(const std::filesystem::path& path) {
  std::ofstream pred(path);
  pred << "x,dh_h0\n";
  const PredictedCurve p = reference_prediction();
  for (std::size_t i = 0; i < p.x.size(); ++i) pred << fmt::format("{:.17g},{:.17g}\n", p.x[i], p.dh_h0[i]);
}

std::filesystem::path compare_in(const std::filesystem::path& dir, const std::string& file, const std::string& t0) {
  const auto r = test::run_cli("compare --measured " + (dir / file).string() + " --predicted " +
                               (dir / "curve.csv").string() + " --tau-h 3 " + t0 + " --out " + (dir / file).string() +
                               ".out");
  EXPECT_EQ(r.status, 0) << file << ": " << r.out;
  return dir / (file + ".out");
}

TEST(CliCompare, ALoggerFileDrawsItsReadingsBeforeT0AndClockStampsCompareAsMinutes) {
  const auto dir = test::scratch_dir("cli_compare_logger");
  const TwoFiles f = same_curve_twice();
  {
    std::ofstream(dir / "dh.csv") << f.dh;
    std::ofstream(dir / "minutes.csv") << f.logger;
    std::ofstream(dir / "stamps.csv") << with_clock_stamps(f.logger, 6, "Z", 'T');
  }
  write_reference_prediction(dir / "curve.csv");
  const auto run = [&](const std::string& file, const std::string& t0) { return compare_in(dir, file, t0); };
  const auto dh = run("dh.csv", ""), minutes = run("minutes.csv", "--t0-h 1.5"),
             stamps = run("stamps.csv", "--t0-at 2026-03-01T07:30:00Z");
  for (const auto& out : {dh, minutes, stamps}) EXPECT_TRUE(test::is_whole_png(out / "compare.png")) << out;
  // the same comparison, point for point (the logger's rows sit on other lines of its file)
  const auto without_lines = [](const std::string& csv) {
    std::string s, row;
    std::istringstream in(csv);
    while (std::getline(in, row)) s += row.substr(row.find(',')) + "\n";
    return s;
  };
  EXPECT_EQ(without_lines(test::read_file(dh / "residuals.csv")), without_lines(test::read_file(minutes / "residuals.csv")));
  EXPECT_EQ(test::read_file(minutes / "residuals.csv"), test::read_file(stamps / "residuals.csv"));
  // the logger's figure adds its readings before t0; in clock stamps it is the same figure
  EXPECT_NE(test::read_file(dh / "compare.png"), test::read_file(minutes / "compare.png"));
  EXPECT_EQ(test::read_file(minutes / "compare.png"), test::read_file(stamps / "compare.png"));
}

// Without readings before t0 a logger file is the Δh/h0 curve in other units: the same figure, byte for byte.
TEST(CliCompare, ALoggerFileWithoutReadingsBeforeT0DrawsTheDhH0CurvesFigure) {
  const auto dir = test::scratch_dir("cli_compare_logger_same_figure");
  const TwoFiles f = same_curve_twice();
  // drop the six readings under load before the swelling start (the two header lines, then rows 3-8)
  std::istringstream in(f.logger);
  std::string row, logger;
  for (int line = 1; std::getline(in, row); ++line)
    if (line <= 2 || line > 8) logger += row + "\n";
  std::ofstream(dir / "dh.csv") << f.dh;
  std::ofstream(dir / "minutes.csv") << logger;
  write_reference_prediction(dir / "curve.csv");
  const auto run = [&](const std::string& file, const std::string& t0) { return compare_in(dir, file, t0); };
  const auto dh = run("dh.csv", ""), minutes = run("minutes.csv", "--t0-h 1.5");
  ASSERT_TRUE(test::is_whole_png(dh / "compare.png"));
  EXPECT_EQ(test::read_file(dh / "compare.png"), test::read_file(minutes / "compare.png"));
}

}  // namespace
}  // namespace swelldem
