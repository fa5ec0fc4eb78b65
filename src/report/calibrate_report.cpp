// The files of a calibration (see calibrate_report.hpp).
#include "swelldem/report/calibrate_report.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "swelldem/report/fit_report.hpp"
#include "swelldem/report/compare_report.hpp"
#include "swelldem/report/json_number.hpp"
#include "swelldem/report/plot.hpp"
#include "swelldem/report/record_figures.hpp"
#include "swelldem/report/run_report.hpp"

namespace swelldem::report {
namespace {

double mean_of(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

std::string fmt_param(const fit::ParameterEstimate& p, const char* unit) {
  if (p.fixed) return fmt::format("{:.6g} {} (fixed)", p.value, unit);
  return fmt::format("{:.6g} {} ± {:.3g} (95 % CI [{:.6g}, {:.6g}])", p.value, unit, p.se, p.ci_low, p.ci_high);
}

std::string band_csv(const EnsemblePrediction& p) {
  const PredictiveBand& b = p.band;
  const bool split = p.packing_band.has_value();
  std::string s = split ? "x,mean,lo,hi,sd,sd_packing,sd_parameters\n" : "x,mean,lo,hi,sd\n";
  for (std::size_t i = 0; i < b.x.size(); ++i) {
    s += fmt::format("{:.10g},{:.10g},{:.10g},{:.10g},{:.10g}", b.x[i], b.mean[i], b.lo[i], b.hi[i], b.sd[i]);
    s += split ? fmt::format(",{:.10g},{:.10g}\n", p.packing_band->sd[i], p.parameter_sd[i]) : "\n";
  }
  return s;
}

// x, then one column per complete member (member_<index>), on the band's grid.
std::string members_csv(const EnsemblePrediction& p) {
  std::vector<PredictedCurve> curves;
  std::string s = "x";
  for (const auto& m : p.members)
    if (m.complete()) {
      curves.push_back(predicted_curve_of(m.run.curve));
      s += fmt::format(",member_{}", m.index);
    }
  s += "\n";
  for (double x : p.band.x) {
    s += fmt::format("{:.10g}", x);
    for (const auto& c : curves) s += fmt::format(",{:.10g}", interpolate(c, x).value_or(NAN));
    s += "\n";
  }
  return s;
}

std::string band_residuals_csv(const BandComparison& c) {
  const bool time = c.against_mean.has_time;
  std::string s = time ? "line,time_s," : "line,";
  s += "x,measured,mean,lo,hi,residual,z,inside\n";
  for (const auto& p : c.points) {
    s += fmt::format("{},", p.line);
    if (time) s += fmt::format("{:.10g},", p.time);
    s += fmt::format("{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{},{}\n", p.x, p.measured, p.mean, p.lo, p.hi,
                     p.mean - p.measured, std::isfinite(p.z) ? fmt::format("{:.6g}", p.z) : "", p.inside ? 1 : 0);
  }
  return s;
}

void plot_ensemble(const std::filesystem::path& out, const CalibrationResult& r) {
  const auto& p = r.prediction;
  const auto& c = r.comparison;
  std::vector<std::vector<double>> band, meas, res;
  for (std::size_t i = 0; i < p.band.x.size(); ++i)
    band.push_back({p.band.x[i], p.band.mean[i], p.band.lo[i], p.band.hi[i], p.band.hi[i] - p.band.mean[i]});
  for (const auto& q : c.points) {
    meas.push_back({q.x, q.measured});
    res.push_back({q.x, q.measured - q.mean});
  }
  std::string body = datablock("band", band) + datablock("meas", meas) + datablock("res", res);
  std::string members;
  int k = 0;
  for (const auto& m : p.members) {
    if (!m.complete()) continue;
    std::vector<std::vector<double>> rows;
    for (const auto& q : m.run.curve) rows.push_back({q.x, q.dh_h0});
    body += datablock(fmt::format("m{}", k), rows);
    members += fmt::format("$m{} u 1:2 w l lw 0.6 lc rgb '#9ab0cc' {}, ", k, k == 0 ? "t 'members'" : "notitle");
    ++k;
  }
  const bool has_band = p.band.factor > 0;
  const bool before = c.against_mean.has_time && !c.against_mean.before_time.empty();  // a logger's readings before t0
  body += before ? "set multiplot layout 3,1 margins 0.1,0.97,0.07,0.95 spacing 0,0.09\n"
                 : "set multiplot layout 2,1 margins 0.1,0.97,0.1,0.92 spacing 0,0.08\n";
  body += fmt::format(
      "set title {}\nset ylabel '{{/Symbol D}}h/h_0'\nset grid\nset key top left\nunset xlabel\n",
      quote(fmt::format("{} members: {:.0f} % of the measured points inside the band; RMSE against the mean {:.3g}",
                        p.band.members, 100.0 * c.inside_fraction, c.against_mean.rmse)));
  body += "plot ";
  if (has_band) body += "$band u 1:3:4 w filledcurves fc rgb '#c6dbef' fs solid 0.6 t '95 % predictive band', ";
  body += members;
  body += "$band u 1:2 w l lw 2.5 lc rgb '#1f4e9c' t 'ensemble mean', $meas u 1:2 w p pt 7 ps 0.6 lc rgb '#c0392b' t 'measured'\n";
  body += "set title ''\nset xlabel 'x'\nset ylabel 'measured - mean'\nset key off\nplot ";
  if (has_band) body += "$band u 1:(-$5):5 w filledcurves fc rgb '#c6dbef' fs solid 0.6, ";
  body += "0 w l lc rgb '#888888' dt 2, $res u 1:2 w p pt 7 ps 0.5 lc rgb '#c0392b'\n";
  if (before) body += before_t0_panel(c.against_mean, p.band.x, p.band.mean, "ensemble mean");
  body += "unset multiplot\n";
  render(out, body, 900, before ? 1150 : 800);
}

// The band's standard deviations at a few x, and their means over x: which source dominates.
std::string sources_table(const EnsemblePrediction& p) {
  const auto& b = p.band;
  std::string md = "| x | mean Δh/h0 | sd, all | sd, packings alone | sd, parameters |\n|---|---|---|---|---|\n";
  const std::size_t n = b.x.size();
  for (std::size_t k = 1; k <= 5; ++k) {
    const std::size_t i = std::min(n - 1, k * (n - 1) / 5);
    md += fmt::format("| {:.3f} | {:.5f} | {:.5f} | {:.5f} | {:.5f} |\n", b.x[i], b.mean[i], b.sd[i],
                      p.packing_band->sd[i], p.parameter_sd[i]);
  }
  md += fmt::format("| mean over x | | {:.5f} | {:.5f} | {:.5f} |\n\n", mean_of(b.sd), mean_of(p.packing_band->sd),
                    mean_of(p.parameter_sd));
  return md;
}

std::string prediction_section(const CalibrationResult& r) {
  const auto& p = r.prediction;
  const auto& s = r.scene;
  const int complete = p.band.members;
  std::string md = "## 3. Ensemble prediction\n\n";
  if (static_cast<int>(p.members.size()) == 1) {
    const auto& run = p.members.front().run;
    md += fmt::format(
        "One DEM run (packing seed {}) with the fitted k0, β_k, γ_k; no band (`--members 1`). h0 = {:.6g} mm; peak "
        "Δh/h0 = {:.5f} at x = {:.4f}; at x = {:.4f}, Δh/h0 = {:.5f}. One packing's path is chaotic: use an ensemble "
        "for a prediction (the default, 32 members).\n\n",
        p.members.front().packing_seed, 1e3 * run.h0, run.peak_dh_h0, run.peak_x, run.final_x, run.final_dh_h0);
    return md;
  }
  md += fmt::format(
      "{} members ({} complete), driver `{}`{}. Member i swells its own packing ({}) with its own draw of (k0, β_k, "
      "γ_k) from the fit's covariance (draw seed {}; fixed parameters stay fixed): the members' spread is the "
      "predictive spread for one lab sample.\n\n",
      p.members.size(), complete, dem::to_string(s.driver),
      s.driver == dem::Driver::quasi_static
          ? fmt::format(" (qs_tolerance = {:g}, {} curve points)", s.qs_tolerance, s.curve_points)
          : fmt::format(" ({} steps)", s.steps),
      r.packings.empty() ? fmt::format("seed {} + i, prepared here", p.members.front().packing_seed)
                         : fmt::format("stored in `{}`", r.packings),
      r.draw_seed);
  for (int i : p.stopped)
    md += fmt::format("- member {} was stopped by a stability guard and left out: {}\n", i,
                      p.members[static_cast<std::size_t>(i)].stop_message());
  if (!p.stopped.empty()) md += "\n";
  md += fmt::format(
      "**The band** is the 95 % prediction interval for one more member at each x: mean ± t({}, 0.975) · sd · "
      "√(1 + 1/{}) = mean ± {:.3f} sd, with mean and sd over the {} members (a quantile of so few members would be "
      "far too narrow). It holds the DEM's scatter over packings and parameters{}. "
      "Band and members: `band.csv`, `members.csv`.\n\n",
      complete - 1, complete, p.band.factor, complete,
      p.band.noise_sd > 0
          ? fmt::format(" and a measurement's noise of sd {:.3g} (--noise-sd): mean ± {:.3f} · √(sd² (1 + 1/{}) + {:.3g}²)",
                        p.band.noise_sd, p.band.t, complete, p.band.noise_sd)
          : ", not the noise of a measurement (give it with --noise-sd)");
  if (p.packing_band) {
    md += "Where the spread comes from: the same packings swelled with the fitted parameters give the packing "
          "scatter alone; what the full spread adds, √(sd² − sd_packings²), is the parameter uncertainty.\n\n";
    md += sources_table(p);
    const double a = mean_of(p.packing_band->sd), b = mean_of(p.parameter_sd);
    md += fmt::format("The {} dominates.\n\n", a >= b ? "packing scatter" : "parameter uncertainty");
  }
  return md;
}

std::string comparison_section(const CalibrationResult& r, bool has_png) {
  const auto& c = r.comparison;
  const auto& cr = c.against_mean;
  std::string md = "## 4. Prediction against the measured curve\n\n";
  if (cr.has_time)
    md += fmt::format("The measured time axis is mapped to x with eq. 3, x_max = {:.4g}, τ = {:.6g} s = {:.4g} h{}.\n\n",
                      cr.x_max, cr.tau, cr.tau / 3600.0,
                      cr.tau_fitted ? fmt::format(" (fitted against the ensemble mean, standard error {:.3g} h)",
                                                  cr.tau_se / 3600.0)
                                    : " (given)");
  md += "The ensemble mean and the band are interpolated linearly in x; measured points outside the predicted x "
        "range are left out.\n\n";
  md += "| metric | value |\n|---|---|\n";
  md += fmt::format(
      "| points | {} (excluded: {}) |\n| inside the 95 % band | {:.1f} % |\n| RMSE against the mean | {:.5f} |\n"
      "| bias (mean − measured) | {:+.5f} |\n| max abs | {:.5f} |\n| R² | {:.4f} |\n\n",
      cr.points.size(), cr.excluded.size(), 100.0 * c.inside_fraction, cr.rmse, cr.bias, cr.max_abs, cr.r2);
  if (has_png) md += "![band, members, mean and measurement; residuals below](compare.png)\n\n";
  md += fmt::format("Per point (mean, band, residual = mean − measured, z = (measured − mean) / {}, inside): "
                    "`residuals.csv`.\n\n",
                    r.prediction.band.noise_sd > 0 ? "√(sd² (1 + 1/N) + σ²), σ the measurement's noise (--noise-sd)"
                                                   : "(sd √(1 + 1/N))");
  return md;
}

// What the numbers do not say by themselves: a beta_k fixed for want of information makes the
// intervals and the band conditional on that value, and a measurement that falls outside the
// band (below 90 % of its points inside a 95 % band) is a disagreement that `infer` can turn into
// knowledge of the parameters. One paragraph per case, none when neither holds.
std::vector<std::string> caveats(const CalibrationResult& r) {
  std::vector<std::string> out;
  const auto& beta = r.fit.beta_choice;
  if (beta.by_data && !beta.free)
    out.push_back(fmt::format(
        "beta_k was fixed at {:g} because these compression tests do not identify it: the intervals of k0 and "
        "gamma_k, and the band, are conditional on that value. `swelldem infer` lets the measured curve inform it "
        "(docs/inference.md).",
        r.fit.beta_k()));
  if (r.prediction.band.members > 1 && r.comparison.inside_fraction < 0.9)
    out.push_back(fmt::format(
        "Only {:.0f} % of the measured points lie inside the 95 % band: the model with these parameters and the "
        "measurement disagree. `swelldem infer` turns the measured curve into a posterior of the parameters "
        "(docs/inference.md).",
        100.0 * r.comparison.inside_fraction));
  return out;
}

// The inputs table: each input file with its sha256; below a manifest, every test file it named.
std::string inputs_table(const CalibrationResult& r) {
  std::string md = "| input | file | sha256 |\n|---|---|---|\n";
  auto row = [&](const std::string& what, const std::string& file, const std::string& sha256) {
    md += fmt::format("| {} | `{}` | `{}` |\n", what, file, sha256);
  };
  row("compression", r.compression.file, r.compression.sha256);
  if (r.data.manifest)
    for (const auto& t : r.data.tests) row(fmt::format("compression test {}", t.id), t.file, t.sha256);
  row("measured", r.measured.file, r.measured.sha256);
  row("scene", r.scene_file.file, r.scene_file.sha256);
  return md + "\n";
}

std::string report_markdown(const CalibrationResult& r, const std::vector<std::string>& files) {
  auto has = [&](const std::string& f) { return std::find(files.begin(), files.end(), f) != files.end(); };
  const auto& fr = r.fit;
  std::string md = "# swelldem calibration report\n\n";
  md += fmt::format("Made by `swelldem calibrate` on {} (wall time {:.1f} s, {} {} × {} threads).\n\n", r.date,
                    r.wall_s, r.ranks, r.ranks == 1 ? "rank" : "ranks", r.threads);
  md += "## 1. Inputs\n\n" + inputs_table(r);
  if (!r.overrides.empty()) {
    md += "Scene overrides:";
    for (const auto& o : r.overrides) md += fmt::format(" `{}`", o);
    md += "\n\n";
  }
  md += fmt::format("Plate force: **F = {:.6g} N** ({}).\n\n", r.scene.force, r.force_how);
  md += "## 2. Stiffness law (eq. 2) fitted to the compression tests\n\n";
  md += fmt::format("Mode `{}`, loss `{}`, {} tests in {} water-content groups; converged: {}.\n\n",
                    fit::to_string(fr.options.mode), fit::to_string(fr.options.loss), fr.n_tests, fr.n_groups,
                    fr.solver.converged ? "yes" : "no");
  md += "| parameter | value |\n|---|---|\n";
  md += fmt::format("| k0 | {} |\n", fmt_param(fr.parameters.k0, "N/m²"));
  md += fmt::format("| β_k | {} |\n", fmt_param(fr.parameters.beta_k, ""));
  md += fmt::format("| γ_k | {} |\n\n", fmt_param(fr.parameters.gamma_k, ""));
  md += report::fit_decisions_markdown(r.data, fr);
  md += fmt::format("RMSE of the group means {:.4g} N/m², R² = {:.4f}, reduced χ² = {:.3g}.", fr.rmse, fr.r2,
                    fr.reduced_chi2);
  if (!fr.flagged_tests.empty()) {
    md += " Flagged tests:";
    for (const auto& t : fr.flagged_tests) md += " `" + t + "`";
  }
  md += "\n\n";
  if (has("fit.png")) md += "![fit of eq. 2](fit.png)\n\n";
  std::string records;  // the records as read, per water content, and the cycles
  for (const auto& f : files)
    if (f.rfind("curves_", 0) == 0 || f == "cycles.png") records += fmt::format("![{}]({})\n", f.substr(0, f.size() - 4), f);
  if (!records.empty()) md += records + "\n";
  md += "Per-group and per-test results, the solver summary and the correlation matrix: `fit.json`; residuals per "
        "test: `fit_residuals.csv`.\n\n";
  md += prediction_section(r);
  md += fmt::format("The scene as run, with the fitted parameters: `scene.toml`.{}\n\n",
                    has("curve.csv") ? " The run's curve: `curve.csv`, its summary: `summary.json`." : "");
  md += comparison_section(r, has("compare.png"));
  md += "## 5. What the band means\n\n"
        "The band is what this model predicts for one sample: a 2D layer of the scene's particles (407 by default), "
        "one new packing and one parameter set from the fit's uncertainty per member. Such a thin layer of a few "
        "hundred grains scatters far more from packing to packing than a lab sample of thousands of grains: a "
        "larger `n_particles` (and `width`) narrows the packing part of the band. ";
  md += r.prediction.band.noise_sd > 0
            ? fmt::format("The band also contains the measurement's own noise as given, sd {:.3g} (--noise-sd), but "
                          "no error of the model itself (2D, the contact law, eq. 2 outside the range of the "
                          "compression data).\n\n",
                          r.prediction.band.noise_sd)
            : "The band does not contain the measurement's own noise, nor any error of the "
              "model itself (2D, the contact law, eq. 2 outside the range of the compression data).\n\n";
  for (const auto& c : caveats(r)) md += c + "\n\n";
  md += "## Files\n\n";
  for (const auto& f : files) md += fmt::format("- `{}`\n", f);
  return md;
}

}  // namespace

nlohmann::json calibration_json(const CalibrationResult& r) {
  const auto& p = r.prediction;
  const auto& cr = r.comparison.against_mean;
  nlohmann::json stopped = nlohmann::json::array();
  for (int i : p.stopped) {
    const auto& m = p.members[static_cast<std::size_t>(i)];
    stopped.push_back({{"index", i}, {"packing_seed", m.packing_seed}, {"stop_message", m.stop_message()}});
  }
  nlohmann::json compare = {{"rmse", cr.rmse},
                            {"bias", cr.bias},
                            {"max_abs", cr.max_abs},
                            {"r2", number_or_null(cr.r2)},
                            {"inside_band", r.comparison.inside_fraction},
                            {"n_points", cr.points.size()},
                            {"n_excluded", cr.excluded.size()},
                            {"residual_definition", "mean - measured"}};
  if (cr.has_time) {
    compare["tau"] = cr.tau;
    compare["tau_fitted"] = cr.tau_fitted;
    if (cr.tau_fitted) compare["tau_se"] = number_or_null(cr.tau_se);
  }
  nlohmann::json band = {{"factor", p.band.factor}, {"mean_sd", mean_of(p.band.sd)}, {"noise_sd", p.band.noise_sd}};
  if (p.packing_band) {
    band["mean_sd_packings"] = mean_of(p.packing_band->sd);
    band["mean_sd_parameters"] = mean_of(p.parameter_sd);
  }
  nlohmann::json j = {
      {"date", r.date},
      {"wall_s", r.wall_s},
      {"threads", r.threads},
      {"ranks", r.ranks},
      {"members", p.members.size()},
      {"members_complete", p.band.members},
      {"draw_seed", r.draw_seed},
      {"stopped", stopped},
      {"fit", {{"k0", r.fit.k0()}, {"beta_k", r.fit.beta_k()}, {"gamma_k", r.fit.gamma_k()}, {"converged", r.fit.solver.converged}}},
      {"force", {{"F_N", r.scene.force}, {"how", r.force_how}}},
      {"driver", dem::to_string(r.scene.driver)},
      {"band", band},
      {"compare", compare},
      {"inputs",
       {{"compression",
         {{"file", r.compression.file}, {"sha256", r.compression.sha256}, {"test_files", test_files_json(r.data)}}},
        {"measured", {{"file", r.measured.file}, {"sha256", r.measured.sha256}}},
        {"scene", {{"file", r.scene_file.file}, {"sha256", r.scene_file.sha256}}},
        {"overrides", r.overrides},
        {"packings", r.packings}}}};
  if (r.stress_kpa) j["force"]["stress_kPa"] = *r.stress_kpa;
  return j;
}

std::vector<std::string> write_calibration(const io::OutputDir& out, const CalibrationResult& r, bool plots) {
  std::vector<std::string> files;
  auto write = [&](const std::string& name, const std::string& text) {
    out.write(name, text);
    files.push_back(name);
  };
  // The fit's own files; its per-point residuals are fit_residuals.csv here, since residuals.csv is the comparison's.
  write("fit.json", report::fit_json(r.data, r.fit).dump(2) + "\n");
  write("fit_residuals.csv", report::residuals_csv(r.data, r.fit));
  if (plots) {
    report::plot_fit(out.path("fit.png"), r.data, r.fit);
    files.push_back("fit.png");
    for (auto& name : write_record_figures(out, r.data)) files.push_back(std::move(name));
  }
  write("scene.toml", dem::to_toml(r.scene));
  const auto& p = r.prediction;
  if (p.members.size() == 1) {
    const auto& run = p.members.front().run;
    write("curve.csv", curve_csv(run));
    write("summary.json", summary_json(r.scene, run).dump(2) + "\n");
    if (plots) {
      plot_curve(out.path("curve.png"), run);
      files.push_back("curve.png");
    }
  } else {
    write("band.csv", band_csv(p));
    write("members.csv", members_csv(p));
  }
  write("residuals.csv", band_residuals_csv(r.comparison));
  if (plots) {
    plot_ensemble(out.path("compare.png"), r);
    files.push_back("compare.png");
  }
  files.push_back("calibrate.json");
  files.push_back("report.md");
  out.write("calibrate.json", calibration_json(r).dump(2) + "\n");
  out.write("report.md", report_markdown(r, files));
  return files;
}

std::string calibration_text(const CalibrationResult& r, const std::string& out) {
  const auto& cr = r.comparison.against_mean;
  const auto& p = r.prediction;
  std::string s = "swelldem calibrate\n";
  s += fmt::format("  fit (eq. 2):   k0 = {:.4g} N/m2, beta_k = {:.4g}, gamma_k = {:.4g}\n", r.fit.k0(), r.fit.beta_k(),
                   r.fit.gamma_k());
  s += fmt::format("  force:         F = {:.4g} N ({})\n", r.scene.force, r.force_how);
  s += fmt::format("  DEM ensemble:  {} members ({} complete), mean final dh/h0 = {:.4f} +- {:.4f} (sd)\n",
                   p.members.size(), p.band.members, p.band.mean.back(), p.band.sd.back());
  if (cr.has_time) s += fmt::format("  tau (eq. 3):   {:.4g} h{}\n", cr.tau / 3600.0, cr.tau_fitted ? " (fitted)" : "");
  s += fmt::format("  vs measured:   {:.0f} % of {} points inside the 95 % band; RMSE {:.4g}, bias {:+.4g}, max {:.4g} "
                   "against the mean\n",
                   100.0 * r.comparison.inside_fraction, cr.points.size(), cr.rmse, cr.bias, cr.max_abs);
  s += fmt::format("  report:        {}/report.md ({:.1f} s in all; ranks: {}, threads: {})\n", out, r.wall_s, r.ranks,
                   r.threads);
  for (const auto& c : caveats(r)) s += "  note:          " + c + "\n";
  return s;
}

std::vector<std::string> calibrate_and_write(const CalibrateOptions& o, CalibrationResult& r) {
  const auto start = std::chrono::steady_clock::now();
  r = calibrate(o);
  io::OutputDir out(o.out);
  std::vector<std::string> files = write_calibration(out, r, o.plots);
  out.commit();
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();  // with the writing
  return files;
}

}  // namespace swelldem::report
