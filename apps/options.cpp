#include "options.hpp"

#include <cmath>
#include <functional>

#include <fmt/format.h>

#include "swelldem/error.hpp"
#include "swelldem/io/input_file.hpp"

namespace swelldem::cli {
namespace {

// A validator on the number an option's text converts to; text that is no number passes through to
// CLI11's conversion, which reports it as a usage error.
CLI::Validator number_check(const std::string& description, const std::string& what, std::function<bool(double)> ok) {
  return CLI::Validator(
      [what, ok](std::string& text) -> std::string {
        double v = 0.0;
        if (!CLI::detail::lexical_cast(text, v)) return "";
        return ok(v) ? "" : fmt::format("must be {}, got {}", what, text);
      },
      description);
}

}  // namespace

CLI::Validator positive() {
  return number_check("> 0", "a finite number > 0", [](double v) { return std::isfinite(v) && v > 0.0; });
}

CLI::Validator non_negative() {
  return number_check(">= 0", "a finite number >= 0", [](double v) { return std::isfinite(v) && v >= 0.0; });
}

CLI::Validator finite() {
  return number_check("finite", "a finite number", [](double v) { return std::isfinite(v); });
}

CLI::Validator unit_interval() {
  return number_check("in (0, 1]", "in (0, 1]", [](double v) { return v > 0.0 && v <= 1.0; });
}

CLI::Validator input_file() {
  return CLI::Validator(
      [](std::string& path) -> std::string {
        const auto problem = io::input_file_problem(path);  // the one check of every input file
        return problem ? fmt::format("'{}': {}", path, *problem) : "";
      },
      "FILE");
}

void refuse_option(std::string_view option, const std::string& why) {
  throw InputError(fmt::format("{}: {}", option, why));
}

}  // namespace swelldem::cli
