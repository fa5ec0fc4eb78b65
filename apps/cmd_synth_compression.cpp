// swelldem synth-compression — synthetic single-particle compression tests with known eq. 2 parameters.
#include <cmath>
#include <cstdio>
#include <memory>

#include <fmt/format.h>

#include "commands.hpp"
#include "swelldem/fit/synthetic.hpp"
#include "swelldem/io/output.hpp"
#include "options.hpp"

namespace swelldem::cli {
namespace {
constexpr double kMaxSyntheticRows = 1e7;

struct SynthCompressionArgs {
  fit::SyntheticOptions s;
  std::vector<double> w_percent = {4.05, 7.89, 9.80, 11.55, 18.1};
  double d_min_um = 625, d_max_um = 800, disp_max_um = 30, disp_step_um = 1;
  double break_min_um = 10, break_max_um = 22;
  std::string out, units = "um-N-percent";
};

void run_synth_compression(const SynthCompressionArgs& o) {
  // Rows = water contents x tests x displacement points: refused above a bound before any allocation.
  const double planned_rows = static_cast<double>(o.w_percent.size()) * o.s.tests_per_group *
                              (std::floor(o.disp_max_um / o.disp_step_um) + 1.0);
  if (planned_rows > kMaxSyntheticRows)
    refuse_option("--displacement-step-um",
                  fmt::format("the file would hold {:.3g} rows (water contents x --tests x displacement points), "
                              "more than {:.0e}; use a larger step or fewer tests",
                              planned_rows, kMaxSyntheticRows));
  fit::SyntheticOptions s = o.s;
  s.x.clear();
  for (double w : o.w_percent) s.x.push_back(w / 100.0);
  s.diameter_min = o.d_min_um * 1e-6;
  s.diameter_max = o.d_max_um * 1e-6;
  s.displacement_max = o.disp_max_um * 1e-6;
  s.displacement_step = o.disp_step_um * 1e-6;
  s.break_min = o.break_min_um * 1e-6;
  s.break_max = o.break_max_um * 1e-6;
  const auto tests = fit::synthesize_compression(s);
  const auto units = o.units == "um-N-percent" ? fit::CsvUnits::um_N_percent : fit::CsvUnits::mm_mN_fraction;
  io::OutputFile out(o.out);
  out.write(fit::compression_csv(tests, units));
  out.commit();
  std::size_t rows = 0;
  for (const auto& t : tests) rows += t.displacement.size();
  std::string broken;
  for (const auto& id : fit::synthetic_broken_ids(s)) broken += (broken.empty() ? "" : ", ") + id;
  std::printf("wrote %s: %zu tests, %zu rows; brittle tests: %s\n", o.out.c_str(), tests.size(), rows,
              broken.empty() ? "none" : broken.c_str());
}

}  // namespace

void add_synth_compression(CLI::App& root) {
  auto o = std::make_shared<SynthCompressionArgs>();
  auto* c = root.add_subcommand(
      "synth-compression",
      "Write synthetic compression tests (long-format CSV) shaped like the paper's appendix: F = k(x) 2r d m_i + e "
      "with k(x) from eq. 2, a lognormal per-test factor m_i (mean 1; coefficient of variation from --cv-dry at the "
      "driest to --cv-wet at the wettest group), Gaussian force noise e and a few brittle breaks. Deterministic for "
      "a given --seed (swelldem::Rng: std::mt19937_64 with 53-bit uniforms and Box-Muller normals). data/compression/ was made with the "
      "defaults.");
  c->add_option("--out", o->out, "output CSV file (written atomically)")->required();
  c->add_option("--units", o->units, "column units: um-N-percent or mm-mN-fraction")
      ->check(CLI::IsMember({"um-N-percent", "mm-mN-fraction"}))
      ->capture_default_str();
  c->add_option("--seed", o->s.seed, "random seed")->capture_default_str();
  c->add_option("--k0", o->s.k0, "k0 of eq. 2 (N/m^2)")->check(positive())->capture_default_str();
  c->add_option("--beta-k", o->s.beta_k, "beta_k of eq. 2, in (0, 1]")->capture_default_str()->check(unit_interval());
  c->add_option("--gamma-k", o->s.gamma_k, "gamma_k of eq. 2, >= 0")->capture_default_str()->check(non_negative());
  c->add_option("--w-percent", o->w_percent, "water contents (%)")
      ->delimiter(',')
      ->capture_default_str()
      ->check(non_negative());
  c->add_option("--tests", o->s.tests_per_group, "tests per water content")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  c->add_option("--diameter-min-um", o->d_min_um, "smallest diameter (um), uniform distribution")
      ->capture_default_str()
      ->check(positive());
  c->add_option("--diameter-max-um", o->d_max_um, "largest diameter (um)")->capture_default_str()->check(positive());
  c->add_option("--displacement-max-um", o->disp_max_um, "last displacement (um)")
      ->capture_default_str()
      ->check(positive());
  c->add_option("--displacement-step-um", o->disp_step_um, "displacement step (um), from 0")
      ->capture_default_str()
      ->check(positive());
  c->add_option("--cv-dry", o->s.cv_dry, "per-test scatter (coefficient of variation) at the driest group")
      ->capture_default_str()
      ->check(non_negative());
  c->add_option("--cv-wet", o->s.cv_wet, "per-test scatter at the wettest group (linear in x between)")
      ->capture_default_str()
      ->check(non_negative());
  c->add_option("--noise-N", o->s.noise, "standard deviation of the force noise (N)")
      ->capture_default_str()
      ->check(non_negative());
  c->add_option("--breaks", o->s.breaks, "number of brittle tests (among the two driest groups)")
      ->capture_default_str()
      ->check(non_negative());
  c->add_option("--break-min-um", o->break_min_um, "earliest break (um)")->capture_default_str()->check(positive());
  c->add_option("--break-max-um", o->break_max_um, "latest break (um)")->capture_default_str()->check(positive());
  c->callback([o] { run_synth_compression(*o); });
}

}  // namespace swelldem::cli
