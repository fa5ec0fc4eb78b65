// swelldem calibrate — the main job: fit eq. 2, predict with the DEM, compare, report.
#include <cmath>
#include <cstdio>
#include <memory>

#include <fmt/format.h>

#include "commands.hpp"
#include "swelldem/calibrate.hpp"
#include "swelldem/error.hpp"
#include "swelldem/parallel.hpp"

namespace swelldem::cli {

void add_calibrate(CLI::App& root) {
  struct Options {
    CalibrateOptions c = default_calibrate_options();
    double force = -1.0, stress_kpa = -1.0, tau_h = -1.0, window_um = 25.0;
    std::string mode = "two-stage", loss = "none";
    std::vector<std::string> fix;
    bool free_beta = false;
    bool json = false, quiet = false, no_plot = false;
  };
  auto o = std::make_shared<Options>();
  o->c.threads = default_threads();
  auto* c = root.add_subcommand(
      "calibrate",
      "The main job. Fits eq. 2 to single-particle compression tests, runs the DEM oedometer with the fitted "
      "k0, beta_k, gamma_k, compares the prediction with a measured dh/h0 curve and writes fit.json, fit.png, "
      "curve.csv, residuals.csv, compare.png and report.md into --out. With no arguments it runs on the shipped "
      "data (data/compression, data/oedometer, data/scenes).");
  c->add_option("--compression", o->c.compression, "compression-test CSV")->capture_default_str();
  c->add_option("--measured", o->c.measured, "measured oedometer CSV (x or time_s/time_min/time_h; dh_h0 or dh_h0_percent)")
      ->capture_default_str();
  c->add_option("--config", o->c.scene, "scene file (TOML)")->capture_default_str();
  c->add_option("--set", o->c.overrides, "override a scene key, key=value (repeatable)");
  c->add_option("--force", o->force, "plate force F in N [default: the scene's]");
  c->add_option("--stress-kpa", o->stress_kpa, "vertical stress in kPa, applied as F = p * W * d_mean");
  c->add_option("--tau-h", o->tau_h, "tau of eq. 3 in hours for a measured time axis [default: fitted]");
  c->add_option("--window-um", o->window_um, "displacement window of the compression fit, um")->capture_default_str();
  c->add_option("--mode", o->mode, "fit mode: two-stage | global")->capture_default_str();
  c->add_option("--loss", o->loss, "robust loss: none | huber | cauchy")->capture_default_str();
  c->add_option("--fix", o->fix, "fix a parameter, name=value (k0 in N/m2); beta_k=0.01 is fixed by default");
  c->add_flag("--free-beta", o->free_beta, "fit beta_k too (barely identifiable when data stop at x ~ 0.18)");
  c->add_option("--ensemble", o->c.ensemble, "DEM runs sampled from the fit covariance for a 95 % band (0 = none)")
      ->capture_default_str()->check(CLI::Range(0, 10000));
  c->add_option("--seed", o->c.ensemble_seed, "seed of the ensemble draws")->capture_default_str();
  c->add_option("--threads", o->c.threads, "parallel ensemble runs [default: cores]")->check(CLI::Range(1, 1024));
  c->add_option("--out", o->c.out, "output folder")->capture_default_str();
  c->add_flag("--no-plot", o->no_plot, "no PNG figures");
  c->add_flag("--json", o->json, "print the summary as one JSON object on stdout");
  c->add_flag("--quiet", o->quiet, "no progress line");
  c->callback([o] {
    CalibrateOptions opt = o->c;
    if (o->force > 0.0) opt.force = o->force;
    else if (o->force != -1.0) throw InputError(fmt::format("--force must be > 0 N, got {}", o->force));
    if (o->stress_kpa > 0.0) opt.stress_kpa = o->stress_kpa;
    else if (o->stress_kpa != -1.0) throw InputError(fmt::format("--stress-kpa must be > 0, got {}", o->stress_kpa));
    if (o->tau_h > 0.0) opt.tau = o->tau_h * 3600.0;
    opt.compression_options.window = o->window_um * 1e-6;
    opt.fit.mode = fit::parse_mode(o->mode);
    opt.fit.loss = fit::parse_loss(o->loss);
    if (o->free_beta) opt.fit.fixed[1].reset();
    for (const auto& f : o->fix) {
      const auto [i, v] = fit::parse_fix(f);
      opt.fit.fixed[static_cast<std::size_t>(i)] = v;
    }
    opt.quiet = o->quiet || o->json;
    opt.plots = !o->no_plot;
    const auto s = calibrate(opt);
    if (o->json) {
      std::printf("%s\n", s.dump(2).c_str());
      return;
    }
    const auto& cmp = s["compare"];
    std::printf("swelldem calibrate\n");
    std::printf("  fit (eq. 2):   k0 = %.4g N/m2, beta_k = %.4g, gamma_k = %.4g\n", s["fit"]["k0"].get<double>(),
                s["fit"]["beta_k"].get<double>(), s["fit"]["gamma_k"].get<double>());
    std::printf("  force:         F = %.4g N (%s)\n", s["force"]["F_N"].get<double>(),
                s["force"]["how"].get<std::string>().c_str());
    std::printf("  DEM:           h0 = %.4f mm, peak dh/h0 = %.4f at x = %.3f, final %.4f (%.1f s)\n",
                1e3 * s["prediction"]["h0"].get<double>(), s["prediction"]["peak_dh_h0"].get<double>(),
                s["prediction"]["peak_x"].get<double>(), s["prediction"]["final_dh_h0"].get<double>(),
                s["prediction"]["wall_s"].get<double>());
    if (cmp.contains("tau")) std::printf("  tau (eq. 3):   %.4g h%s\n", cmp["tau"].get<double>() / 3600.0,
                                         cmp["tau_fitted"].get<bool>() ? " (fitted)" : "");
    std::printf("  vs measured:   RMSE %.4g, bias %+.4g, max %.4g, R2 %.4f over %d points\n",
                cmp["rmse"].get<double>(), cmp["bias"].get<double>(), cmp["max_abs"].get<double>(),
                cmp["r2"].is_null() ? NAN : cmp["r2"].get<double>(), cmp["n_points"].get<int>());
    std::printf("  report:        %s/report.md (%.1f s in all)\n", s["out"].get<std::string>().c_str(),
                s["wall_s"].get<double>());
  });
}

}  // namespace swelldem::cli
