#include "swelldem/report/fit_report.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "swelldem/error.hpp"
#include "swelldem/fit/lack_of_fit.hpp"
#include "swelldem/fit/test_flags.hpp"
#include "swelldem/report/json_number.hpp"
#include "swelldem/report/plot.hpp"
#include "swelldem/report/record_figures.hpp"

namespace swelldem::report {

using namespace swelldem::fit;  // the fit's types and helpers, written out here
namespace {

nlohmann::json matrix(const Eigen::Matrix3d& m) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) a.push_back({number_or_null(m(i, 0)), number_or_null(m(i, 1)), number_or_null(m(i, 2))});
  return a;
}

// "w_percent" → value in percent; "x" → fraction.
bool percent(const CompressionData& d) { return d.units.water == "w_percent"; }
double water_out(const CompressionData& d, double x) { return percent(d) ? x * 100.0 : x; }
std::string water_label(const CompressionData& d) { return percent(d) ? "w [%]" : "x [-]"; }
// "force_mN" → "mN"
std::string unit_of(const std::string& column) {
  const auto u = column.rfind('_');
  return u == std::string::npos ? column : column.substr(u + 1);
}

const char* unit_name(Parameter p) { return p == Parameter::k0 ? "N/m^2" : "1"; }


nlohmann::json lack_of_fit_json(const FitResult& r) {
  const LackOfFit& l = r.lack_of_fit;
  nlohmann::json worst = nlohmann::json::array();
  for (std::size_t g : l.worst_groups) worst.push_back({{"x", r.groups[g].x}, {"z", r.groups[g].z}});
  return {{"tested", l.tested},
          {"p_value", number_or_null(l.p_value)},
          {"rejected", l.rejected},
          {"level", l.level},
          {"accepted", l.rejected && r.options.accept_lack_of_fit},
          {"statistic", number_or_null(l.statistic)},
          {"dof", l.dof},
          {"method",
           r.options.weights == Weights::uniform
               ? "uniform weights: lack of fit against pure error, F = [sum n (mean - k(x))^2 / (groups - free "
                 "parameters)] / [sum (n - 1) sd^2 / (tests - groups)]"
               : "each group mean against the curve: t = (mean - k(x)) / SE with n - 1 dof, mapped to the normal "
                 "score of equal tail probability; sum of squares against chi2(groups - free parameters)"},
          {"worst_groups", worst}};
}

}  // namespace

std::string fit_decisions_markdown(const CompressionData& d, const FitResult& r) {
  std::string md =
      fmt::format("**β_k**, {}: {}.\n\n", r.beta_choice.by_data ? "chosen by the data" : "as the options set it",
                  r.beta_choice.reason);
  const LackOfFit& l = r.lack_of_fit;
  if (!l.tested)
    md += "**Lack of fit.** Not tested: as many water contents as free parameters leave no degree of freedom.\n\n";
  else if (!l.rejected)
    md += fmt::format("**Lack of fit.** p = {:.2g} (level {:g}): eq. 2 is not rejected by the group means.\n\n",
                      l.p_value, l.level);
  else
    md += fmt::format("**Lack of fit.** {}.{}\n\n", lack_of_fit_message(d, r),
                      r.options.accept_lack_of_fit ? " The run went on because --accept-lack-of-fit was given." : "");
  if (r.n_brittle > 0)
    md += fmt::format("**Brittle tests.** {} test{}, by a force drop or a window R² below {:g}: {}; {}.\n\n",
                      r.n_brittle, r.n_brittle == 1 ? "" : "s", r.options.min_r2, brittle_tests_text(d, r.options.min_r2),
                      r.n_excluded > 0 ? "left out of the group means and the fit" : "kept in the group means");
  return md;
}

namespace {

std::string decisions_text(const CompressionData& d, const FitResult& r) {
  std::string s = fmt::format("  beta_k {}\n", r.beta_choice.reason);
  const LackOfFit& l = r.lack_of_fit;
  if (!l.tested)
    s += "  lack of fit: not tested (as many water contents as free parameters)\n";
  else if (!l.rejected)
    s += fmt::format("  lack of fit: p = {:.2g} (statistic {:.3g} on {:g} dof): eq. 2 is not rejected at {:g}\n",
                     l.p_value, l.statistic, l.dof, l.level);
  else
    s += fmt::format("\n  LACK OF FIT: {}.\n  The numbers below describe the best eq. 2 curve, not a calibration{}.\n",
                     lack_of_fit_message(d, r),
                     r.options.accept_lack_of_fit ? " (accepted with --accept-lack-of-fit)" : "");
  if (r.n_excluded > 0)
    s += fmt::format("  {} brittle test{} left out of the fit: {}\n", r.n_excluded, r.n_excluded == 1 ? "" : "s",
                     brittle_tests_text(d, r.options.min_r2));
  return s + "\n";
}

}  // namespace

nlohmann::json to_json(const FitResult& r) {
  nlohmann::json j;
  nlohmann::json params = nlohmann::json::object();
  for (Parameter p : kParameters) {
    const auto& e = r.parameters[p];
    params[parameter_name(p)] = {{"value", e.value},
                                  {"se", number_or_null(e.se)},
                                  {"ci95", {number_or_null(e.ci_low), number_or_null(e.ci_high)}},
                                  {"fixed", e.fixed},
                                  {"dof", number_or_null(e.dof)},
                                  {"unit", unit_name(p)}};
  }
  params["beta_k"]["chosen_by"] = r.beta_choice.by_data ? "data" : "options";
  params["beta_k"]["why"] = r.beta_choice.reason;
  params["beta_k"]["choice_p_value"] = number_or_null(r.beta_choice.p_value);  // F test of free against fixed (null if none)
  j["parameters"] = params;
  j["parameter_order"] = nlohmann::json::array();
  for (Parameter p : kParameters) j["parameter_order"].push_back(parameter_name(p));
  j["covariance"] = matrix(r.covariance);
  j["correlation"] = matrix(r.correlation);
  j["rmse"] = r.rmse;
  j["rmse_unit"] = "N/m^2";
  j["r2"] = r.r2;
  j["n_tests"] = r.n_tests;
  j["n_groups"] = r.n_groups;
  j["n_points"] = r.n_points;
  j["flagged_tests"] = r.flagged_tests;
  j["converged"] = r.solver.converged;
  j["warnings"] = r.warnings;
  j["mode"] = to_string(r.options.mode);
  j["weights"] = to_string(r.options.weights);
  j["loss"] = to_string(r.options.loss);
  j["chi2"] = number_or_null(r.chi2);
  j["reduced_chi2"] = number_or_null(r.reduced_chi2);
  j["dof"] = r.dof;
  j["covariance_scaled"] = r.covariance_scaled;
  j["lack_of_fit"] = lack_of_fit_json(r);
  j["brittle"] = {{"handling", to_string(r.options.brittle)}, {"n_brittle", r.n_brittle}, {"n_excluded", r.n_excluded}};
  if (r.options.mode == FitMode::global) {
    j["rmse_points_N"] = r.rmse_points;
    j["sigma_noise_N"] = r.sigma_noise;
  }
  return j;
}

namespace {

nlohmann::json groups_json(const CompressionData& d, const FitResult& r) {
  nlohmann::json groups = nlohmann::json::array();
  for (std::size_t g = 0; g < d.groups.size(); ++g) {
    const auto& G = d.groups[g];
    const auto& o = r.groups[g];
    nlohmann::json ids = nlohmann::json::array();
    for (std::size_t i : G.tests) ids.push_back(d.tests[i].id);
    groups.push_back({{"x", G.x},
                      {"count", G.count},
                      {"mean", G.mean},
                      {"sd", G.sd},
                      {"se", G.se},
                      {"median", G.median},
                      {"mad_sd", G.mad_sd},
                      {"used_count", o.count},
                      {"used_mean", number_or_null(o.mean)},
                      {"used_se", number_or_null(o.se)},
                      {"fitted", o.fitted},
                      {"residual", number_or_null(o.residual)},
                      {"z", o.z},
                      {"fitted_se", o.band_se},
                      {"tau", o.tau},
                      {"flag_scale", o.flag_scale},
                      {"tests", ids}});
  }
  return groups;
}

// Why a test is flagged, as words a script can test for.
nlohmann::json flags_json(const CompressionTest& t, const TestFit& o, const FitOptions& opt) {
  nlohmann::json f = nlohmann::json::array();
  if (t.brittle_break.found) f.push_back("break");
  if (t.contact.toe_flag) f.push_back("toe");
  if (t.r2 < opt.min_r2) f.push_back("low_r2");
  if (std::abs(o.z) > opt.flag_z) f.push_back("outlier");
  if (o.excluded) f.push_back("excluded");
  return f;
}

nlohmann::json cycles_json(const CompressionTest& t) {
  nlohmann::json c = nlohmann::json::array();
  for (const Cycle& y : t.cycles)
    c.push_back({{"loading", number_or_null(y.loading)},
                 {"unloading", number_or_null(y.unloading)},
                 {"relaxation", number_or_null(y.relaxation)},
                 {"relaxation_fraction", number_or_null(y.relaxation_fraction)},
                 {"peak_displacement_um", y.peak_displacement * 1e6},
                 {"peak_force_N", y.peak_force}});
  return c;
}

nlohmann::json tests_json(const CompressionData& d, const FitResult& r) {
  nlohmann::json tests = nlohmann::json::array();
  for (std::size_t i = 0; i < d.tests.size(); ++i) {
    const auto& t = d.tests[i];
    const auto& o = r.tests[i];
    tests.push_back({{"id", t.id},
                     {"w_percent", t.x * 100.0},
                     {"stiffness", t.stiffness},
                     {"contact_um", t.contact.displacement * 1e6},
                     {"contact_found", t.contact.found},
                     {"tare_N", t.contact.tare},
                     {"noise_N", number_or_null(t.contact.noise)},
                     {"window_r2", t.r2},
                     {"break_um", t.brittle_break.found ? nlohmann::json(t.brittle_break.displacement * 1e6)
                                                        : nlohmann::json(nullptr)},
                     {"flags", flags_json(t, o, r.options)},
                     {"cycles", cycles_json(t)},
                     {"n_readings", t.raw_displacement.size()},
                     {"x", t.x},
                     {"diameter_m", t.diameter},
                     {"diameter_given", t.diameter_given},
                     {"n_points", t.displacement.size()},
                     {"n_window", t.n_window},
                     {"apparent_stiffness_N_per_m", t.apparent_stiffness},
                     {"k", t.stiffness},
                     {"r2", t.r2},
                     {"fitted", o.fitted},
                     {"residual", o.residual},
                     {"z", o.z},
                     {"weight", o.weight},
                     {"effect", o.effect},
                     {"point_weight", o.point_weight},
                     {"flagged", o.flagged},
                     {"excluded", o.excluded},
                     {"reason", o.reason},
                     {"first_line", t.line.empty() ? 0 : t.line.front()}});
  }
  return tests;
}

}  // namespace

namespace {

nlohmann::json cycle_summary_json(const CycleSummary& c) {
  nlohmann::json lr = nlohmann::json::array(), ur = nlohmann::json::array();
  for (double v : c.loading_ratio) lr.push_back(number_or_null(v));
  for (double v : c.unloading_ratio) ur.push_back(number_or_null(v));
  return {{"cyclic_tests", c.tests},
          {"cycles", c.cycles},
          {"loading_ratio", lr},
          {"unloading_ratio", ur},
          {"unloading_to_loading", number_or_null(c.unloading_to_loading)},
          {"tolerance", c.tolerance},
          {"loading_constant", c.loading_constant},
          {"unloading_constant", c.unloading_constant},
          {"unloading_differs", c.unloading_differs}};
}

std::string cycles_text(const CycleSummary& c) {
  if (c.tests == 0) return "";
  const auto ratios = [](const std::vector<double>& v) {
    std::string s;
    for (double x : v) s += fmt::format("{}{:.3f}", s.empty() ? "" : " ", x);
    return s;
  };
  std::string s = fmt::format("  cyclic tests: {} with up to {} cycles\n", c.tests, c.cycles);
  s += fmt::format("    loading stiffness / first cycle's, per cycle: {} -> {} through the cycles (within {:g} %)\n",
                   ratios(c.loading_ratio), c.loading_constant ? "constant" : "NOT constant", 100.0 * c.tolerance);
  s += fmt::format("    unloading stiffness / first cycle's, per cycle: {} -> {}\n", ratios(c.unloading_ratio),
                   c.unloading_constant ? "constant" : "NOT constant");
  s += fmt::format("    unloading / loading stiffness: {:.3f} -> {}\n", c.unloading_to_loading,
                   c.unloading_differs ? "the unloading stiffness differs from the loading one"
                                       : "the same within the tolerance");
  return s;
}

}  // namespace

nlohmann::json test_files_json(const CompressionData& d) {
  nlohmann::json files = nlohmann::json::array();
  if (!d.manifest) return files;
  for (const auto& t : d.tests) files.push_back({{"test_id", t.id}, {"file", t.file}, {"sha256", t.sha256}});
  return files;
}

nlohmann::json fit_json(const CompressionData& d, const FitResult& r) {
  nlohmann::json j = to_json(r);
  j["input"] = {{"file", d.file},
                {"sha256", d.sha256},
                {"test_files", test_files_json(d)},
                {"columns",
                 {{"water", d.units.water},
                  {"displacement", d.units.displacement},
                  {"force", d.units.force},
                  {"diameter", d.units.diameter.empty() ? nlohmann::json(nullptr) : nlohmann::json(d.units.diameter)}}},
                {"window_m", d.window},
                {"contact",
                 {{"rule", to_string(d.contact.rule)},
                  {"threshold_sd", d.contact.threshold},
                  {"baseline_readings", d.contact.min_baseline},
                  {"at_break", d.contact.end_at_break ? "end" : "keep"}}},
                {"cyclic_stiffness", to_string(d.cyclic)}};
  j["cycles"] = cycle_summary_json(d.cycles);
  j["options"] = {{"mode", to_string(r.options.mode)},
                  {"weights", to_string(r.options.weights)},
                  {"loss", to_string(r.options.loss)},
                  {"loss_scale", r.options.loss_scale},
                  {"starts", r.options.starts},
                  {"min_r2", r.options.min_r2},
                  {"flag_z", r.options.flag_z},
                  {"beta", r.options.choose_beta && r.options.fixed.beta_k ? "auto"
                           : r.options.fixed.beta_k                       ? "fixed"
                                                                      : "free"},
                  {"brittle", to_string(r.options.brittle)},
                  {"lack_of_fit_level", r.options.lack_of_fit_level},
                  {"accept_lack_of_fit", r.options.accept_lack_of_fit}};
  j["groups"] = groups_json(d, r);
  j["tests"] = tests_json(d, r);
  j["solver"] = {{"converged", r.solver.converged},
                 {"termination", r.solver.termination},
                 {"message", r.solver.message},
                 {"iterations", r.solver.iterations},
                 {"starts_tried", r.solver.starts_tried},
                 {"starts_converged", r.solver.starts_converged},
                 {"initial_cost", r.solver.initial_cost},
                 {"final_cost", r.solver.final_cost},
                 {"linear_solver", r.solver.linear_solver},
                 {"seconds", r.solver.seconds}};
  return j;
}

namespace {

// How the contacts were found: how many tests had readings before contact, the range of contacts and noise.
std::string contact_text(const CompressionData& d) {
  std::size_t found = 0;
  double c_lo = 1e300, c_hi = -1e300, n_lo = 1e300, n_hi = -1e300;
  for (const auto& t : d.tests) {
    if (!t.contact.found) continue;
    ++found;
    c_lo = std::min(c_lo, t.contact.displacement), c_hi = std::max(c_hi, t.contact.displacement);
    n_lo = std::min(n_lo, t.contact.noise), n_hi = std::max(n_hi, t.contact.noise);
  }
  if (found == 0)
    return d.contact.rule == ContactRule::off ? "  contact: the files' displacement zero (--contact off)\n"
                                              : "  contact: every test starts at contact (no readings before it)\n";
  return fmt::format("  contact ({}): found in {} of {} tests at {:.3g} .. {:.3g} um of the readings; noise sd "
                     "{:.3g} .. {:.3g} mN; displacements re-zeroed there\n",
                     to_string(d.contact.rule), found, d.tests.size(), c_lo * 1e6, c_hi * 1e6, n_lo * 1e3, n_hi * 1e3);
}

}  // namespace

std::string fit_text(const CompressionData& d, const FitResult& r) {
  std::string s;
  const double w_lo = water_out(d, d.groups.front().x), w_hi = water_out(d, d.groups.back().x);
  s += fmt::format("swelldem fit: {}\n", d.file.empty() ? "(in memory)" : d.file);
  s += fmt::format("  {} tests at {} water contents ({} = {:g} .. {:g}{}), {} points with 0 < displacement <= {:g} um\n",
                   r.n_tests, r.n_groups, percent(d) ? "w" : "x", w_lo, w_hi, percent(d) ? " %" : "", r.n_points,
                   d.window * 1e6);
  const char* weights = r.options.weights == Weights::uniform ? "uniform weights" : "weights 1/SE^2 of the group means";
  if (r.options.mode == FitMode::global)
    weights = "all points; per-test random effects";
  s += fmt::format("  mode {} ({}), loss {}\n", to_string(r.options.mode), weights, to_string(r.options.loss));
  s += decisions_text(d, r);
  s += fmt::format("  {:<14} {:>12} {:>11}   {}\n", "parameter", "value", "SE", "95 % interval");
  for (Parameter p : kParameters) {
    const auto& e = r.parameters[p];
    const std::string name = p == Parameter::k0 ? "k0 [N/m^2]" : parameter_name(p);
    if (e.fixed)
      s += fmt::format("  {:<14} {:>12.6g} {:>11}\n", name, e.value, "fixed");
    else
      s += fmt::format("  {:<14} {:>12.6g} {:>11.3g}   [{:.4g}, {:.4g}]\n", name, e.value, e.se, e.ci_low, e.ci_high);
  }
  std::vector<Parameter> free;
  for (Parameter p : kParameters)
    if (!r.parameters[p].fixed) free.push_back(p);
  for (std::size_t a = 0; a < free.size(); ++a)
    for (std::size_t b = a + 1; b < free.size(); ++b)
      s += fmt::format("  correlation {}-{}: {:.3f}\n", parameter_name(free[a]), parameter_name(free[b]),
                       r.correlation(index(free[a]), index(free[b])));
  if (r.covariance_scaled) {
    if (r.options.weights == Weights::uniform && r.options.mode == FitMode::two_stage)
      s += fmt::format("  residual sd {:.4g} N/m^2 ({} dof); covariance scaled by it, Student t intervals\n",
                       std::sqrt(r.reduced_chi2), r.dof);
    else
      s += fmt::format("  reduced chi2 of the group means {:.3g} ({} dof); covariance scaled by it, Student t "
                       "intervals\n",
                       r.reduced_chi2, r.dof);
  } else {
    s += "  as many water contents as free parameters: covariance from the weights alone, normal intervals\n";
  }
  s += fmt::format("  RMSE {:.4g} N/m^2, R2 {:.4f} (group means)\n", r.rmse, r.r2);
  if (r.options.mode == FitMode::global)
    s += fmt::format("  points: RMSE {:.4g} N, measurement noise sigma {:.4g} N\n", r.rmse_points, r.sigma_noise);
  s += "\n";
  s += fmt::format("  {:>8} {:>5} {:>12} {:>11} {:>12} {:>11} {:>7}\n", percent(d) ? "w [%]" : "x", "tests",
                   "mean k", "sd", "fitted", "residual", "z");
  for (std::size_t g = 0; g < d.groups.size(); ++g) {
    const auto& G = d.groups[g];
    const auto& o = r.groups[g];
    const std::string count =
        o.count == G.count ? fmt::format("{}", G.count) : fmt::format("{}/{}", o.count, G.count);
    s += fmt::format("  {:>8.4g} {:>5} {:>12.4g} {:>11.3g} {:>12.4g} {:>11.3g} {:>7.2f}\n", water_out(d, G.x), count,
                     o.mean, o.sd, o.fitted, o.residual, o.z);
  }
  s += "\n";
  if (r.flagged_tests.empty()) {
    s += "  flagged tests: none\n";
  } else {
    s += fmt::format("  flagged tests ({}):\n", r.flagged_tests.size());
    for (std::size_t i = 0; i < d.tests.size(); ++i)
      if (r.tests[i].flagged)
        s += fmt::format("    {} ({} {:g}): {}{}\n", d.tests[i].id, percent(d) ? "w" : "x", water_out(d, d.tests[i].x),
                         r.tests[i].reason,
                         r.options.loss == Loss::none ? ""
                         : r.options.mode == FitMode::global
                             ? fmt::format(" [robust weight {:.2f}, of its points {:.2f}]", r.tests[i].weight,
                                           r.tests[i].point_weight)
                             : fmt::format(" [robust weight {:.2f}]", r.tests[i].weight));
  }
  s += contact_text(d);
  s += cycles_text(d.cycles);
  for (const auto& w : r.warnings) s += fmt::format("  warning: {}\n", w);
  s += fmt::format("  {} ({}, {} iterations, {} of {} starts converged)\n",
                   r.solver.converged ? "converged" : "NOT converged", r.solver.termination, r.solver.iterations,
                   r.solver.starts_converged, r.solver.starts_tried);
  return s;
}

std::string residuals_csv(const CompressionData& d, const FitResult& r) {
  const std::string fu = unit_of(d.units.force);
  std::string s = fmt::format("test_id,{},{},{},in_window,line_force_{},model_force_{},residual_{}\n", d.units.water,
                              d.units.displacement, d.units.force, fu, fu, fu);
  for (std::size_t i = 0; i < d.tests.size(); ++i) {
    const auto& t = d.tests[i];
    const auto& o = r.tests[i];
    const double K = (o.fitted + o.effect) * t.diameter;  // N/m: eq. 2 · 2r (+ random effect)
    for (std::size_t j = 0; j < t.displacement.size(); ++j) {
      const double dd = t.displacement[j];
      const bool in = in_window(dd, d.window);
      const double line = t.apparent_stiffness * dd, model = K * dd;
      s += fmt::format("{},{:.10g},{:.10g},{:.10g},{},{:.8g},{:.8g},{:.8g}\n", t.id, t.x / d.units.water_to_si,
                       dd / d.units.displacement_to_si, t.force[j] / d.units.force_to_si, in ? 1 : 0,
                       line / d.units.force_to_si, model / d.units.force_to_si,
                       (t.force[j] - model) / d.units.force_to_si);
    }
  }
  return s;
}

void plot_fit(const std::filesystem::path& out, const CompressionData& d, const FitResult& r) {
  std::vector<std::vector<double>> tests, flagged, groups, band;
  for (std::size_t i = 0; i < d.tests.size(); ++i)
    (r.tests[i].flagged ? flagged : tests).push_back({water_out(d, d.tests[i].x), d.tests[i].stiffness});
  for (const auto& o : r.groups)  // the means the fit used (without the brittle tests when they are left out)
    if (o.count > 0) groups.push_back({water_out(d, o.x), o.mean, o.sd});
  double crit = 0;
  for (Parameter p : kParameters)
    if (!r.parameters[p].fixed) crit = r.parameters[p].critical;
  const double x_hi = d.groups.back().x * 1.15;
  for (int i = 0; i <= 200; ++i) {
    const double x = x_hi * i / 200.0;
    const double k = r.stiffness(x), se = r.stiffness_se(x);
    band.push_back({water_out(d, x), k, k - crit * se, k + crit * se});
  }
  std::string body = report::datablock("tests", tests) + report::datablock("groups", groups) +
                     report::datablock("band", band);
  if (!flagged.empty()) body += report::datablock("flagged", flagged);
  const std::string title = fmt::format(
      "eq. 2 ({}): k_0 = {:.4g} N/m^2, {{/Symbol b}}_k = {:.4g}{}, {{/Symbol g}}_k = {:.4g}{}", to_string(r.options.mode),
      r.k0(), r.beta_k(), r.parameters.beta_k.fixed ? " (fixed)" : "", r.gamma_k(), r.parameters.gamma_k.fixed ? " (fixed)" : "");
  body += fmt::format(
      "set title {}\nset xlabel {}\nset ylabel 'k = apparent stiffness / (2r)  [N/m^2]'\nset grid\nset key top right\n"
      "set format y '%.1t{{/Symbol \\264}}10^{{%T}}'\nset xrange [0:{:.10g}]\nset yrange [0:*]\n"
      "plot $band u 1:3:4 w filledcurves fs transparent solid 0.25 noborder lc rgb '#1f4e9c' t '95 % confidence band', "
      "$band u 1:2 w l lw 2.5 lc rgb '#1f4e9c' t 'fit', "
      "$tests u 1:2 w p pt 7 ps 0.6 lc rgb '#888888' t 'single tests', "
      "$groups u 1:2:3 w yerrorbars pt 5 ps 1.1 lc rgb '#000000' t 'group mean {{/Symbol \\261}} sd'{}\n",
      report::quote(title), report::quote(water_label(d)), water_out(d, x_hi),
      flagged.empty() ? "" : ", $flagged u 1:2 w p pt 2 ps 1.3 lw 2 lc rgb '#c0392b' t 'flagged tests'");
  report::render(out, body);
}

void write_fit_outputs(const io::OutputDir& out, const CompressionData& d, const FitResult& r, bool plot) {
  out.write("fit.json", fit_json(d, r).dump(2) + "\n");
  out.write("residuals.csv", residuals_csv(d, r));
  if (!plot) return;
  plot_fit(out.path("fit.png"), d, r);
  write_record_figures(out, d);
}

}  // namespace swelldem::report
