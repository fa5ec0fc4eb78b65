#include "options.hpp"

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <thread>

#include <fmt/format.h>

#include "swelldem/error.hpp"
#include "swelldem/io/input_file.hpp"
#include "swelldem/io/number.hpp"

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

// The checked conversion of one numeric option's text, rewritten canonical when it passes.
CLI::Validator checked_number(const std::string& type) {
  return CLI::Validator(
      [type](std::string& text) -> std::string {
        std::string why;
        // Text that is no number at all is left to CLI11's conversion, a usage error (exit 1); text that
        // CLI11 would still read (hexadecimal, an octal 010, a hexadecimal float) is refused here.
        auto no_number = [&] {
          double any = 0.0;
          return (why == "expected a number" || why == "expected a whole number") &&
                 !CLI::detail::lexical_cast(text, any);
        };
        if (type == "FLOAT") {
          const auto v = io::to_real(text, &why);
          if (v) text = fmt::format("{}", *v == 0.0 ? 0.0 : *v);  // -0 is 0: "-0" passes ">= 0" and divides as -0
          return v || no_number() ? "" : why;
        }
        if (type == "UINT") {
          const auto v = io::to_unsigned(text, std::numeric_limits<std::uint64_t>::max(), &why);
          if (v) text = fmt::format("{}", *v);
          return v || (no_number() && text.find('-') == std::string::npos) ? "" : fmt::format("{} (got {})", why, text);
        }
        const auto v = io::to_integer(text, std::numeric_limits<std::int64_t>::lowest(),
                                      std::numeric_limits<std::int64_t>::max(), &why);
        if (v) text = fmt::format("{}", *v);
        return v || no_number() ? "" : fmt::format("{} (got {})", why, text);
      },
      "", "checked number");
}

}  // namespace

void check_every_number(CLI::App& app) {
  for (CLI::Option* opt : app.get_options()) {
    std::string type = opt->get_type_name();  // "FLOAT:>= 0": the type, then its checks
    type = type.substr(0, type.find(':'));
    for (const char* numeric : {"FLOAT", "UINT", "INT"})
      if (type == numeric) {
        opt->check(checked_number(numeric));
        break;
      }
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) check_every_number(*sub);
}

int max_threads() { return std::max(4, static_cast<int>(std::thread::hardware_concurrency())); }

CLI::Validator thread_count(int least) {
  return CLI::Validator(
      [least](std::string& text) -> std::string {
        const auto v = io::to_integer(text, least, max_threads());
        return v ? "" : fmt::format("must be a whole number from {} to {} (the cores of this machine, or 4; more "
                                    "threads only wait for each other), got {}",
                                    least, max_threads(), text);
      },
      fmt::format("{}..{}", least, max_threads()));
}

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

CLI::Validator fraction() {
  return number_check("in [0, 1)", "in [0, 1) (a fraction of dh/h0)", [](double v) { return v >= 0.0 && v < 1.0; });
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
