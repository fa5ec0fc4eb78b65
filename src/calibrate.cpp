#include "swelldem/calibrate.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <mutex>

#include <fmt/format.h>

#include "swelldem/dem/simulation.hpp"
#include "swelldem/ensemble.hpp"
#include "swelldem/error.hpp"
#include "swelldem/fit/fit_report.hpp"
#include "swelldem/io/output.hpp"
#include "swelldem/parallel.hpp"
#include "swelldem/report/compare_report.hpp"
#include "swelldem/report/progress.hpp"
#include "swelldem/report/run_report.hpp"

namespace fs = std::filesystem;

namespace swelldem {
namespace {

std::string fmt_param(const fit::ParameterEstimate& p, const char* unit) {
  if (p.fixed) return fmt::format("{:.6g} {} (fixed)", p.value, unit);
  return fmt::format("{:.6g} {} ± {:.3g} (95 % CI [{:.6g}, {:.6g}])", p.value, unit, p.se, p.ci_low, p.ci_high);
}

// report.md: read top to bottom; refers only to files written beside it.
std::string report_markdown(const nlohmann::json& s, const fit::FitResult& fr, const CompareResult& cr,
                            const dem::RunResult& run, const std::vector<std::string>& files) {
  auto has = [&](const std::string& f) { return std::find(files.begin(), files.end(), f) != files.end(); };
  std::string md = "# swelldem calibration report\n\n";
  md += fmt::format("Made by `swelldem calibrate` on {} (wall time {:.1f} s).\n\n", s["date"].get<std::string>(),
                    s["wall_s"].get<double>());
  md += "## 1. Inputs\n\n| input | file | sha256 |\n|---|---|---|\n";
  for (const char* k : {"compression", "measured", "scene"})
    md += fmt::format("| {} | `{}` | `{}` |\n", k, s["inputs"][k]["file"].get<std::string>(),
                      s["inputs"][k]["sha256"].get<std::string>());
  md += "\n";
  if (!s["inputs"]["overrides"].empty()) {
    md += "Scene overrides:";
    for (const auto& o : s["inputs"]["overrides"]) md += fmt::format(" `{}`", o.get<std::string>());
    md += "\n\n";
  }
  md += fmt::format("Plate force: **F = {:.6g} N** ({}).\n\n", s["force"]["F_N"].get<double>(),
                    s["force"]["how"].get<std::string>());
  md += "## 2. Stiffness law (eq. 2) fitted to the compression tests\n\n";
  md += fmt::format("Mode `{}`, loss `{}`, {} tests in {} water-content groups; converged: {}.\n\n",
                    fit::to_string(fr.options.mode), fit::to_string(fr.options.loss), fr.n_tests, fr.n_groups,
                    fr.solver.converged ? "yes" : "no");
  md += "| parameter | value |\n|---|---|\n";
  md += fmt::format("| k0 | {} |\n", fmt_param(fr.parameters[0], "N/m²"));
  md += fmt::format("| β_k | {} |\n", fmt_param(fr.parameters[1], ""));
  md += fmt::format("| γ_k | {} |\n\n", fmt_param(fr.parameters[2], ""));
  md += fmt::format("RMSE of the group means {:.4g} N/m², R² = {:.4f}, reduced χ² = {:.3g}.", fr.rmse, fr.r2,
                    fr.reduced_chi2);
  if (!fr.flagged_tests.empty()) {
    md += " Flagged tests:";
    for (const auto& t : fr.flagged_tests) md += " `" + t + "`";
  }
  md += "\n\n";
  if (has("fit.png")) md += "![fit of eq. 2](fit.png)\n\n";
  md += "Per-group and per-test results, the solver summary and the correlation matrix: `fit.json`";
  md += has("fit_residuals.csv") ? "; residuals per test: `fit_residuals.csv`.\n\n" : ".\n\n";
  md += "## 3. DEM prediction\n\n";
  md += fmt::format(
      "The scene (`scene.toml`, as run) with the fitted k0, β_k, γ_k. h0 = {:.6g} mm at equilibrium under F at "
      "x = 0. Peak Δh/h0 = {:.5f} at x = {:.4f}; at x = {:.4f}, Δh/h0 = {:.5f}. {} time steps in {:.1f} s "
      "({:.3g} particle-steps/s).\n\n",
      1e3 * run.h0, run.peak_dh_h0, run.peak_x, run.final_x, run.final_dh_h0, run.steps, run.wall_s,
      run.particle_steps_per_s);
  if (has("curve.png")) md += "![DEM prediction](curve.png)\n\n";
  md += "Curve: `curve.csv`; run summary: `summary.json`.\n\n";
  md += "## 4. Prediction against the measured curve\n\n";
  if (cr.has_time)
    md += fmt::format("The measured time axis is mapped to x with eq. 3, x_max = {:.4g}, τ = {:.6g} s = {:.4g} h{}.\n\n",
                      cr.x_max, cr.tau, cr.tau / 3600.0,
                      cr.tau_fitted ? fmt::format(" (fitted by Ceres, standard error {:.3g} h)", cr.tau_se / 3600.0)
                                    : " (given)");
  md += "Residual = predicted − measured; the prediction is interpolated linearly in x; measured points outside "
        "the predicted x range are left out.\n\n";
  md += "| metric | value |\n|---|---|\n";
  md += fmt::format("| points | {} (excluded: {}) |\n| RMSE | {:.5f} |\n| MAE | {:.5f} |\n| max abs | {:.5f} |\n"
                    "| bias | {:+.5f} |\n| R² | {:.4f} |\n\n",
                    cr.points.size(), cr.excluded.size(), cr.rmse, cr.mae, cr.max_abs, cr.bias, cr.r2);
  if (has("compare.png")) md += "![measured and predicted, residuals below](compare.png)\n\n";
  md += "Residuals per point: `residuals.csv`.\n\n";
  if (s.contains("ensemble")) {
    const auto& e = s["ensemble"];
    md += "## 5. Uncertainty band\n\n";
    md += fmt::format(
        "{} DEM runs with (k0, β_k, γ_k) drawn from the fit's covariance (seed {}); the band in `compare.png` is "
        "the pointwise 2.5–97.5 % quantile range of Δh/h0(x) (`band.csv`). Mean band width {:.5f}.\n\n",
        e["members"].get<int>(), e["seed"].get<std::uint64_t>(), e["mean_width"].get<double>());
  }
  md += "## Files\n\n";
  for (const auto& f : files) md += fmt::format("- `{}`\n", f);
  return md;
}

std::string now_utc() {
  const auto t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return buf;
}

}  // namespace

CalibrateOptions default_calibrate_options() {
  CalibrateOptions o;
  const std::string root = SWELLDEM_SOURCE_DIR;
  o.compression = root + "/data/compression/synthetic_couscous.csv";
  o.measured = root + "/data/oedometer/measured_F0.5N.csv";
  o.scene = root + "/data/scenes/oedometer.toml";
  return o;
}

double force_from_stress(const dem::Scene& scene, double stress_pa) {
  return stress_pa * scene.width * 0.5 * (scene.d_min + scene.d_max);
}

nlohmann::json calibrate(const CalibrateOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  nlohmann::json s;
  s["date"] = now_utc();

  // Inputs first: every refusal happens before any long computation.
  dem::Scene scene = dem::load_scene(o.scene, o.overrides);
  if (o.force && o.stress_kpa) throw InputError("give either --force or --stress-kpa, not both");
  std::string how = "from the scene file";
  if (o.force) {
    scene.force = *o.force;
    how = "given with --force";
  } else if (o.stress_kpa) {
    scene.force = force_from_stress(scene, *o.stress_kpa * 1e3);
    how = fmt::format("from the stress p = {:.6g} kPa as F = p · W · d̄ with W = {:.6g} mm and d̄ = {:.6g} µm (the "
                      "2D layer is one mean diameter thick)",
                      *o.stress_kpa, scene.width * 1e3, 0.5 * (scene.d_min + scene.d_max) * 1e6);
  }
  const fit::CompressionData data = fit::read_compression_csv(o.compression, o.compression_options);
  const MeasuredCurve measured = read_measured_curve(o.measured);
  s["inputs"] = {{"compression", {{"file", o.compression}, {"sha256", data.sha256}}},
                 {"measured", {{"file", o.measured}, {"sha256", io::sha256_file(o.measured)}}},
                 {"scene", {{"file", o.scene}, {"sha256", io::sha256_file(o.scene)}}},
                 {"overrides", o.overrides}};
  s["force"] = {{"F_N", scene.force}, {"how", how}};
  if (o.stress_kpa) s["force"]["stress_kPa"] = *o.stress_kpa;

  // 1. Fit eq. 2.
  const fit::FitResult fr = fit::fit_stiffness(data, o.fit);
  scene.k0 = fr.k0();
  scene.beta_k = fr.beta_k();
  scene.gamma_k = fr.gamma_k();
  dem::validate(scene);

  // 2. DEM prediction with the fitted parameters.
  report::Progress bar("DEM prediction", o.quiet);
  dem::RunOptions ro;
  ro.progress = report::run_progress(bar);
  const dem::RunResult run = dem::run_oedometer(scene, ro);
  bar.finish();
  if (!run.complete)
    throw NumericalError(fmt::format("the DEM prediction stopped: {} (no output written)", run.stop_message));
  const PredictedCurve predicted = predicted_curve_of(run.curve, "DEM prediction");

  // 3. Compare.
  CompareOptions co;
  co.x_max = scene.x_max;
  co.tau = o.tau;
  const CompareResult cr = compare(measured, predicted, co);

  // 4. Optional uncertainty band from the fit covariance.
  std::optional<report::Band> band;
  if (o.ensemble > 0) {
    const Eigen::Vector3d mean(fr.k0(), fr.beta_k(), fr.gamma_k());
    const auto draws = sample_parameters(mean, fr.covariance, o.ensemble, o.ensemble_seed);
    std::vector<dem::RunResult> members(draws.size());
    report::Progress progress(fmt::format("ensemble ({} DEM runs)", draws.size()), o.quiet);
    std::mutex m;
    std::size_t done = 0;
    parallel_for(draws.size(), o.threads, [&](std::size_t i) {
      dem::Scene si = scene;
      si.k0 = draws[i][0];
      si.beta_k = draws[i][1];
      si.gamma_k = draws[i][2];
      members[i] = dem::run_oedometer(si, dem::RunOptions{});
      const std::lock_guard<std::mutex> lock(m);
      progress.update(static_cast<double>(++done) / static_cast<double>(draws.size()));
    });
    progress.finish();
    std::vector<PredictedCurve> curves;
    nlohmann::json failed = nlohmann::json::array();
    for (std::size_t i = 0; i < members.size(); ++i) {
      if (!members[i].complete) {
        failed.push_back({{"k0", draws[i][0]}, {"beta_k", draws[i][1]}, {"gamma_k", draws[i][2]},
                          {"stop_message", members[i].stop_message}});
        continue;
      }
      curves.push_back(predicted_curve_of(members[i].curve, fmt::format("ensemble member {}", i)));
    }
    if (!failed.empty())
      throw NumericalError(fmt::format("{} of {} ensemble runs were stopped by a stability guard (first: {})",
                                       failed.size(), members.size(), failed[0]["stop_message"].get<std::string>()));
    const QuantileBand q = pointwise_band(curves, predicted.x);
    band = report::Band{q.x, q.lo, q.hi, fmt::format("95 % band ({} runs)", curves.size())};
    double width = 0.0;
    for (std::size_t i = 0; i < q.x.size(); ++i) width += q.hi[i] - q.lo[i];
    s["ensemble"] = {{"members", static_cast<int>(curves.size())},
                     {"seed", o.ensemble_seed},
                     {"mean_width", q.x.empty() ? 0.0 : width / static_cast<double>(q.x.size())}};
  }

  // 5. Write everything into a staging folder; commit at the end.
  io::OutputDir out(o.out);
  std::vector<std::string> files;
  auto wrote = [&](const std::string& f) { files.push_back(f); };
  // The fit's own files; its per-point residuals are fit_residuals.csv here,
  // since residuals.csv is the comparison's.
  out.write("fit.json", fit::fit_json(data, fr).dump(2) + "\n");
  wrote("fit.json");
  out.write("fit_residuals.csv", fit::residuals_csv(data, fr));
  wrote("fit_residuals.csv");
  if (o.plots) {
    fit::plot_fit(out.path("fit.png"), data, fr);
    wrote("fit.png");
  }
  out.write("scene.toml", dem::to_toml(scene));
  wrote("scene.toml");
  out.write("curve.csv", report::curve_csv(run));
  wrote("curve.csv");
  out.write("summary.json", report::summary_json(scene, run).dump(2) + "\n");
  wrote("summary.json");
  out.write("residuals.csv", report::residuals_csv(cr));
  wrote("residuals.csv");
  if (band) {
    std::string csv = "x,lo,hi\n";
    for (std::size_t i = 0; i < band->x.size(); ++i)
      csv += fmt::format("{:.10g},{:.10g},{:.10g}\n", band->x[i], band->lo[i], band->hi[i]);
    out.write("band.csv", csv);
    wrote("band.csv");
  }
  if (o.plots) {
    report::plot_curve(out.path("curve.png"), run);
    wrote("curve.png");
    report::plot_compare(out.path("compare.png"), cr, predicted, band ? &*band : nullptr);
    wrote("compare.png");
  }
  s["fit"] = {{"k0", fr.k0()}, {"beta_k", fr.beta_k()}, {"gamma_k", fr.gamma_k()}, {"converged", fr.solver.converged}};
  s["prediction"] = {{"h0", run.h0},           {"peak_dh_h0", run.peak_dh_h0}, {"peak_x", run.peak_x},
                     {"final_dh_h0", run.final_dh_h0}, {"steps", run.steps}, {"wall_s", run.wall_s}};
  s["compare"] = report::to_json(cr);
  s["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  wrote("calibrate.json");
  wrote("report.md");
  out.write("calibrate.json", s.dump(2) + "\n");
  out.write("report.md", report_markdown(s, fr, cr, run, files));
  out.commit();
  s["out"] = out.destination().string();
  s["files"] = files;
  return s;
}

}  // namespace swelldem
