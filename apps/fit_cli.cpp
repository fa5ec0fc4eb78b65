#include "fit_cli.hpp"

#include "options.hpp"
#include "swelldem/workflow/option_words.hpp"

namespace swelldem::cli {

void add_fit_options(CLI::App& c, FitCli& o) {
  const std::string group = "Fit of eq. 2";
  c.add_option("--mode", o.mode,
               "two-stage: eq. 2 against the group means (the paper); global: all raw points in the window, "
               "with a random effect per test")
      ->check(CLI::IsMember({"two-stage", "global"}))
      ->capture_default_str()
      ->group(group);
  c.add_option("--weights", o.weights, "two-stage weights: se (1/SE^2 of each group mean) or uniform")
      ->check(CLI::IsMember({"se", "uniform"}))
      ->capture_default_str()
      ->group(group);
  c.add_option("--loss", o.loss,
               "robust loss: none, huber or cauchy. two-stage: acts on single tests (outlying tests); global: on "
               "single tests and single points (the points after a brittle break)")
      ->check(CLI::IsMember({"none", "huber", "cauchy"}))
      ->capture_default_str()
      ->group(group);
  c.add_option("--loss-scale", o.loss_scale,
               "robust loss scale in standard deviations [default: 1.345 huber, 2.385 cauchy]")
      ->check(positive())
      ->group(group);
  o.beta_option =
      c.add_option("--beta", o.beta,
                   "how beta_k is chosen. auto: fitted when the data identify and need it (the fit with beta_k free "
                   "passes every check, leaves a degree of freedom, and an F test of the group means rejects the "
                   "fixed value at p < 0.01), otherwise fixed at 0.01 (the paper's Table 1) or at the --fix beta_k "
                   "value; free: always fitted (refused when not identified); fixed: fixed at 0.01 or the --fix "
                   "value. --fix beta_k=V alone means --beta fixed")
          ->check(CLI::IsMember({"auto", "free", "fixed"}))
          ->capture_default_str()
          ->group(group);
  c.add_option("--fix", o.fix, "fix a parameter, NAME=VALUE (k0 in N/m^2, beta_k, gamma_k); repeatable")
      ->group(group);
  c.add_option("--free", o.free, "fit a parameter (beta_k: the same as --beta free); repeatable")
      ->check(CLI::IsMember({"k0", "beta_k", "gamma_k"}))
      ->group(group);
  c.add_option("--brittle", o.brittle,
               "tests whose window R^2 is below --min-r2 (brittle breaks): include them in the group means, or "
               "exclude them from the fit (they stay flagged either way)")
      ->check(CLI::IsMember({"include", "exclude"}))
      ->capture_default_str()
      ->group(group);
  c.add_option("--min-r2", o.min_r2, "flag tests whose R^2 within the window is below this (brittle)")
      ->capture_default_str()
      ->check(finite())
      ->group(group);
  c.add_option("--flag-z", o.flag_z,
               "flag tests further than this many robust sd (Qn) from the median of their own water content")
      ->check(positive())
      ->capture_default_str()
      ->group(group);
  c.add_option("--lack-of-fit-level", o.lack_of_fit_level,
               "level of the lack-of-fit test of eq. 2 against the group means: rejected when p is below it")
      ->check(CLI::Range(1e-12, 0.5))
      ->capture_default_str()
      ->group(group);
  c.add_flag("--accept-lack-of-fit", o.accept_lack_of_fit,
             "go on when the lack-of-fit test rejects eq. 2 (the rejection is still reported); without it fit "
             "exits 3 after writing its outputs and calibrate stops before the DEM")
      ->group(group);
  c.add_option("--starts", o.starts, "at most this many starting points (log-linear + profile scan over gamma_k)")
      ->check(CLI::Range(1, 100))
      ->capture_default_str()
      ->group(group);
  c.add_option("--max-iterations", o.max_iterations,
               "Ceres iterations allowed per solve; a start that needs more counts as not converged")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->group(group);
}

fit::FitOptions fit_options(const FitCli& o) {
  FitWords w;
  w.mode = o.mode;
  w.weights = o.weights;
  w.loss = o.loss;
  w.loss_scale = o.loss_scale;
  w.beta = o.beta;
  w.beta_given = o.beta_option != nullptr && o.beta_option->count() > 0;
  w.fix = o.fix;
  w.free = o.free;
  w.brittle = o.brittle;
  w.starts = o.starts;
  w.max_iterations = o.max_iterations;
  w.min_r2 = o.min_r2;
  w.flag_z = o.flag_z;
  w.lack_of_fit_level = o.lack_of_fit_level;
  w.accept_lack_of_fit = o.accept_lack_of_fit;
  return swelldem::fit_options(w);
}

}  // namespace swelldem::cli
