#include "swelldem/fit/fit_options.hpp"

#include <cmath>
#include <exception>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "swelldem/error.hpp"
#include "swelldem/io/number.hpp"

namespace swelldem::fit {

void check_options(const CompressionData& data, const FitOptions& options) {
  if (data.groups.empty() || data.tests.empty()) throw InputError("no compression tests to fit");
  if (options.starts < 1) throw InputError("--starts must be >= 1");
  if (options.max_iterations < 1) throw InputError("--max-iterations must be >= 1");
  if (options.loss_scale < 0 || !std::isfinite(options.loss_scale)) throw InputError("--loss-scale must be > 0");
  if (!(options.lack_of_fit_level > 0 && options.lack_of_fit_level < 1))
    throw InputError(fmt::format("--lack-of-fit-level must be in (0, 1), got {}", options.lack_of_fit_level));
  if (!(options.beta_level > 0 && options.beta_level < 1))
    throw InputError(fmt::format("the level of the beta_k test must be in (0, 1), got {}", options.beta_level));
  for (Parameter p : kParameters) {
    const std::optional<double>& v = options.fixed[p];
    if (v && !within_bounds(p, *v))
      throw InputError(fmt::format("--fix {}={}: outside its range ({})", parameter_name(p), *v, bounds_text(p)));
  }
}

std::string to_string(FitMode m) { return m == FitMode::two_stage ? "two-stage" : "global"; }
std::string to_string(Weights w) { return w == Weights::standard_error ? "se" : "uniform"; }
std::string to_string(Loss l) { return l == Loss::none ? "none" : l == Loss::huber ? "huber" : "cauchy"; }
std::string to_string(Brittle b) { return b == Brittle::include ? "include" : "exclude"; }

FitMode parse_mode(const std::string& s) {
  if (s == "two-stage") return FitMode::two_stage;
  if (s == "global") return FitMode::global;
  throw InputError(fmt::format("unknown fit mode '{}': expected two-stage or global", s));
}
Weights parse_weights(const std::string& s) {
  if (s == "se") return Weights::standard_error;
  if (s == "uniform") return Weights::uniform;
  throw InputError(fmt::format("unknown weights '{}': expected se or uniform", s));
}
Loss parse_loss(const std::string& s) {
  if (s == "none") return Loss::none;
  if (s == "huber") return Loss::huber;
  if (s == "cauchy") return Loss::cauchy;
  throw InputError(fmt::format("unknown loss '{}': expected none, huber or cauchy", s));
}
Brittle parse_brittle(const std::string& s) {
  if (s == "include") return Brittle::include;
  if (s == "exclude") return Brittle::exclude;
  throw InputError(fmt::format("unknown brittle handling '{}': expected include or exclude", s));
}

std::pair<Parameter, double> parse_fix(const std::string& s) {
  const auto eq = s.find('=');
  const std::optional<Parameter> p = parameter_named(s.substr(0, eq));
  if (eq == std::string::npos || !p)
    throw InputError(fmt::format("--fix '{}': expected NAME=VALUE with NAME one of k0, beta_k, gamma_k", s));
  const std::string v = s.substr(eq + 1);
  std::string why;
  const auto value = io::to_real(v, &why);  // the one conversion of every number (io/number.hpp)
  if (!value) throw InputError(fmt::format("--fix '{}': '{}' is not a number: {}", s, v, why));
  return {*p, *value};
}

}  // namespace swelldem::fit
