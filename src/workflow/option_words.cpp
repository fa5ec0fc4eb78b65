#include "swelldem/workflow/option_words.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "swelldem/error.hpp"

namespace swelldem {
namespace {

[[noreturn]] void refuse(const std::string& option, const std::string& why) {
  throw InputError(fmt::format("{}: {}", option, why));
}

void check_member(const std::string& option, const std::string& value, const std::vector<std::string>& allowed) {
  if (std::find(allowed.begin(), allowed.end(), value) != allowed.end()) return;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  refuse(option, fmt::format("'{}' is not one of {}", value, list));
}

// The ranges `swelldem fit --help` states for the numeric options.
void check_ranges(const FitWords& w) {
  if (!(std::isfinite(w.loss_scale) && w.loss_scale >= 0.0))
    refuse("--loss-scale", fmt::format("must be a finite number > 0, got {}", w.loss_scale));
  if (w.starts < 1 || w.starts > 100) refuse("--starts", fmt::format("must be in [1, 100], got {}", w.starts));
  if (w.max_iterations < 1) refuse("--max-iterations", fmt::format("must be > 0, got {}", w.max_iterations));
  if (!std::isfinite(w.min_r2)) refuse("--min-r2", fmt::format("must be a finite number, got {}", w.min_r2));
  if (!(std::isfinite(w.flag_z) && w.flag_z > 0.0))
    refuse("--flag-z", fmt::format("must be a finite number > 0, got {}", w.flag_z));
  if (!(w.lack_of_fit_level >= 1e-12 && w.lack_of_fit_level <= 0.5))
    refuse("--lack-of-fit-level", fmt::format("must be in [1e-12, 0.5], got {}", w.lack_of_fit_level));
  check_member("--mode", w.mode, {"two-stage", "global"});
  check_member("--weights", w.weights, {"se", "uniform"});
  check_member("--loss", w.loss, {"none", "huber", "cauchy"});
  check_member("--beta", w.beta, {"auto", "free", "fixed"});
  check_member("--brittle", w.brittle, {"include", "exclude"});
  for (const auto& name : w.free) check_member("--free", name, {"k0", "beta_k", "gamma_k"});
}

// beta_k from --beta, --fix beta_k=V and --free beta_k; contradictions are refused.
void choose_beta(const FitWords& w, bool fix_beta, bool free_beta, fit::FitOptions& f) {
  auto conflict = [](const std::string& what) { refuse("--beta", what + " contradict each other"); };
  if (w.beta == "free") {
    if (fix_beta) conflict("--beta free and --fix beta_k");
    f.fixed.beta_k.reset();
  } else if (w.beta == "fixed") {
    if (free_beta) conflict("--beta fixed and --free beta_k");
    f.choose_beta = false;
  } else if (free_beta) {
    if (w.beta_given) conflict("--beta auto and --free beta_k");
    f.fixed.beta_k.reset();
  } else {
    f.choose_beta = w.beta_given || !fix_beta;  // --fix beta_k=V alone fixes beta_k; with --beta auto V is the fallback
  }
}

}  // namespace

fit::FitOptions fit_options(const FitWords& w) {
  check_ranges(w);
  fit::FitOptions f;
  f.mode = fit::parse_mode(w.mode);
  f.weights = fit::parse_weights(w.weights);
  f.loss = fit::parse_loss(w.loss);
  f.loss_scale = w.loss_scale;
  f.brittle = fit::parse_brittle(w.brittle);
  f.starts = w.starts;
  f.max_iterations = w.max_iterations;
  f.min_r2 = w.min_r2;
  f.flag_z = w.flag_z;
  f.lack_of_fit_level = w.lack_of_fit_level;
  f.accept_lack_of_fit = w.accept_lack_of_fit;
  bool fix_beta = false;
  fit::PerParameter<bool> given{};  // a parameter fixed twice is refused, not the last value kept
  for (const auto& s : w.fix) {
    const auto [p, v] = fit::parse_fix(s);
    const char* name = fit::parameter_name(p);
    if (std::find(w.free.begin(), w.free.end(), name) != w.free.end())
      refuse("--fix", fmt::format("--fix {} and --free {} contradict each other", s, name));
    if (given[p])
      refuse("--fix", fmt::format("{} is fixed twice (at {} and at {}); give it once", name, *f.fixed[p], v));
    given[p] = true;
    f.fixed[p] = v;
    fix_beta = fix_beta || p == fit::Parameter::beta_k;
  }
  const bool free_beta = std::find(w.free.begin(), w.free.end(), "beta_k") != w.free.end();
  for (const auto& name : w.free)
    if (name != "beta_k") f.fixed[*fit::parameter_named(name)].reset();
  choose_beta(w, fix_beta, free_beta, f);
  return f;
}

char separator_of(const std::string& s) {
  if (s == "," || s == "comma") return ',';
  if (s == ";" || s == "semicolon") return ';';
  if (s == "tab" || s == "\\t" || s == "\t") return '\t';
  return 0;
}

io::ReadOptions read_options(const ReadWords& w) {
  if (!w.delimiter.empty() && separator_of(w.delimiter) == 0)
    refuse("--delimiter", fmt::format("expected ',', ';' or tab, got '{}'", w.delimiter));
  if (!w.decimal.empty() && w.decimal != "." && w.decimal != ",")
    refuse("--decimal", fmt::format("expected '.' or ',', got '{}'", w.decimal));
  if (w.header_row < 0) refuse("--header-row", fmt::format("must be a line number >= 1, got {}", w.header_row));
  io::ReadOptions o;
  for (const auto& spec : w.columns) o.columns.push_back(io::parse_column_mapping(spec));
  o.header_row = w.header_row;
  o.delimiter = w.delimiter.empty() ? 0 : separator_of(w.delimiter);
  o.decimal = w.decimal.empty() ? 0 : w.decimal.front();
  return o;
}

}  // namespace swelldem
