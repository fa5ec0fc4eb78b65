// swelldem fit — k0, beta_k, gamma_k of eq. 2 from single-particle compression tests.
#include <cstdio>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "swelldem/error.hpp"
#include "swelldem/fit/compression.hpp"
#include "swelldem/fit/fit_report.hpp"
#include "swelldem/fit/stiffness_fit.hpp"
#include "swelldem/io/output.hpp"
#include "options.hpp"

namespace swelldem::cli {

void add_fit(CLI::App& root) {
  struct Options {
    std::string file, out;
    bool json = false, no_plot = false;
    std::string mode = "two-stage", weights = "se", loss = "none";
    double loss_scale = 0.0;
    double window_um = 25.0;
    double diameter_um = 0.0;
    std::vector<std::string> fix, free;
    int starts = 3, max_iterations = 200;
    double min_r2 = 0.95, flag_z = 3.5;
  };
  auto o = std::make_shared<Options>();
  auto* c = root.add_subcommand(
      "fit",
      "Fit eq. 2, k(x) = k0 [beta_k + (1 - beta_k) exp(-gamma_k x)], to single-particle compression tests "
      "(long-format CSV: test_id; w_percent or x; displacement_um|_mm|_m; force_N|_mN; optional "
      "diameter_um|_mm|_m). Per test: apparent stiffness k~ = sum(F d)/sum(d^2) over 0 < d <= window, k = k~/(2r). "
      "By default beta_k is FIXED at 0.01 (the paper's Table 1): water contents up to ~0.18 cannot identify it "
      "together with gamma_k; use --free beta_k to fit all three. Uncertainty: ceres::Covariance scaled by the "
      "reduced chi2 of the group means, 95 % intervals with Student t (water contents - free parameters dof). "
      "Unidentifiable or rank-deficient fits are refused with advice (exit 3).");
  c->add_option("file", o->file, "compression-test CSV")->required()->check(input_file());
  c->add_option("--out", o->out, "results folder: fit.json, residuals.csv, fit.png (written atomically)");
  c->add_flag("--json", o->json, "print one JSON object on stdout instead of a table");
  c->add_flag("--no-plot", o->no_plot, "with --out: do not draw fit.png");
  c->add_option("--mode", o->mode,
                "two-stage: eq. 2 against the group means (the paper); global: all raw points in the window, "
                "with a random effect per test")
      ->check(CLI::IsMember({"two-stage", "global"}))
      ->capture_default_str();
  c->add_option("--weights", o->weights, "two-stage weights: se (1/SE^2 of each group mean) or uniform")
      ->check(CLI::IsMember({"se", "uniform"}))
      ->capture_default_str();
  c->add_option("--loss", o->loss, "robust loss: none, huber or cauchy. two-stage: acts on single tests (outlying tests); global: on single "
                "tests and single points (the points after a brittle break)")
      ->check(CLI::IsMember({"none", "huber", "cauchy"}))
      ->capture_default_str();
  c->add_option("--loss-scale", o->loss_scale,
                "robust loss scale in standard deviations [default: 1.345 huber, 2.385 cauchy]")
      ->check(positive());
  c->add_option("--window-um", o->window_um, "displacement window for the apparent stiffness (um)")
      ->check(positive())
      ->capture_default_str();
  c->add_option("--diameter-um", o->diameter_um,
                "diameter (um) for tests without one [default: the mean of the file's diameters]")
      ->check(positive());
  c->add_option("--fix", o->fix,
                "fix a parameter, NAME=VALUE (k0 in N/m^2, beta_k, gamma_k); repeatable [default: beta_k=0.01]");
  c->add_option("--free", o->free, "fit a parameter that is fixed by default (beta_k); repeatable")
      ->check(CLI::IsMember({"k0", "beta_k", "gamma_k"}));
  c->add_option("--starts", o->starts, "at most this many starting points (log-linear + profile scan over gamma_k)")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  c->add_option("--max-iterations", o->max_iterations,
                "Ceres iterations allowed per solve; a start that needs more counts as not converged")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  c->add_option("--min-r2", o->min_r2, "flag tests whose R^2 within the window is below this")
      ->capture_default_str()
      ->check(finite());
  c->add_option("--flag-z", o->flag_z, "flag tests further than this many robust sd from the curve")
      ->check(positive())
      ->capture_default_str();
  c->callback([o] {
    fit::CompressionOptions copt;
    copt.window = o->window_um * 1e-6;
    copt.diameter = o->diameter_um * 1e-6;
    fit::FitOptions fopt;
    fopt.mode = fit::parse_mode(o->mode);
    fopt.weights = fit::parse_weights(o->weights);
    fopt.loss = fit::parse_loss(o->loss);
    fopt.loss_scale = o->loss_scale;
    fopt.starts = o->starts;
    fopt.max_iterations = o->max_iterations;
    fopt.min_r2 = o->min_r2;
    fopt.flag_z = o->flag_z;
    for (const auto& name : o->free) fopt.fixed[static_cast<std::size_t>(fit::parameter_index(name))].reset();
    for (const auto& f : o->fix) {
      const auto [i, v] = fit::parse_fix(f);
      fopt.fixed[static_cast<std::size_t>(i)] = v;
    }
    std::optional<io::OutputClaim> claim;  // refuses an --out that holds the input before any work
    if (!o->out.empty()) claim.emplace(o->out, io::TargetKind::folder, std::vector<std::filesystem::path>{o->file});
    const fit::CompressionData data = fit::read_compression_csv(o->file, copt);
    const fit::FitResult result = fit::fit_stiffness(data, fopt);
    if (!o->out.empty()) {
      io::OutputDir out(o->out);
      fit::write_fit_outputs(out, data, result, !o->no_plot);
      out.commit();
    }
    if (o->json)
      std::printf("%s\n", fit::to_json(result).dump(2).c_str());
    else
      std::printf("%s", fit::fit_text(data, result).c_str());
  });
}

}  // namespace swelldem::cli
