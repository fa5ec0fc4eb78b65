#include "fit_cli.hpp"

#include "options.hpp"
#include "swelldem/workflow/option_words.hpp"

namespace swelldem::cli {

void add_fit_options(CLI::App& c, FitWords& o) {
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
  c.add_option("--beta", o.beta,
               "how beta_k is chosen. auto: fitted when the data identify and need it (the fit with beta_k free "
               "passes every check, leaves a degree of freedom, and an F test of the group means rejects the "
               "fixed value at p < 0.01), otherwise fixed at 0.01 (the paper's Table 1) or at the --fix beta_k "
               "value; free: always fitted (refused when not identified); fixed: fixed at 0.01 or the --fix "
               "value. --fix beta_k=V alone means --beta fixed")
      ->check(CLI::IsMember({"auto", "free", "fixed"}))
      ->each([&o](const std::string&) { o.beta_given = true; })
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
      ->check(positive())
      ->capture_default_str()
      ->group(group);
}

void add_record_options(CLI::App& c, RecordCli& o) {
  const std::string group = "Compression records";
  c.add_option("--contact", o.contact,
               "how the contact is found in each test's readings. toe: the tare (median) and noise (robust sd) of the "
               "readings before contact, the onset where the force rises --contact-sd noise sd above the tare, and "
               "the contact where the initial linear loading branch (onset to onset + window) extended meets zero "
               "force; onset: the last reading in the noise; off: the file's displacement zero, forces as read. A "
               "file with fewer than --baseline-readings readings in the noise before the force rises starts at "
               "contact and is read as written")
      ->check(CLI::IsMember({"toe", "onset", "off"}))
      ->capture_default_str()
      ->group(group);
  c.add_option("--contact-sd", o.contact_sd,
               "onset threshold, in noise sd above the tare (3 readings in a row). Forces below zero are data "
               "down to 10 noise sd below the tare; a test with a reading beyond that is refused")
      ->check(positive())
      ->capture_default_str()
      ->group(group);
  c.add_option("--baseline-readings", o.baseline_readings,
               "readings in the noise before contact needed to measure tare and noise")
      ->check(CLI::Range(std::size_t{2}, std::size_t{100000}))
      ->capture_default_str()
      ->group(group);
  c.add_option("--at-break", o.at_break,
               "a brittle break (the force drops below 90 % of its maximum by more than 10 noise sd): end: the "
               "window ends at the reading before the drop; keep: the window runs on past it (the break still "
               "flags the test)")
      ->check(CLI::IsMember({"end", "keep"}))
      ->capture_default_str()
      ->group(group);
  c.add_option("--cyclic", o.cyclic,
               "stiffness k of a cyclic test for eq. 2: first: its first loading branch (the virgin curve, like a "
               "test that loads once); mean: the mean loading stiffness of its cycles")
      ->check(CLI::IsMember({"first", "mean"}))
      ->capture_default_str()
      ->group(group);
  c.add_option("--cycle-tolerance", o.cycle_tolerance,
               "relative change of the mean loading (unloading) stiffness from the first cycle within which it "
               "counts as constant through the cycles; also the unloading/loading difference reported")
      ->check(CLI::Range(1e-6, 0.99))
      ->capture_default_str()
      ->group(group);
}

void apply_record_options(const RecordCli& o, fit::CompressionOptions& c) {
  c.contact.rule = fit::parse_contact_rule(o.contact);
  c.contact.threshold = o.contact_sd;
  c.contact.min_baseline = o.baseline_readings;
  c.contact.end_at_break = o.at_break == "end";
  c.cyclic = fit::parse_cyclic_stiffness(o.cyclic);
  c.cycle_tolerance = o.cycle_tolerance;
}

}  // namespace swelldem::cli
