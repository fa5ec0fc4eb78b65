#include "input_cli.hpp"

#include <algorithm>

#include "options.hpp"
#include "swelldem/error.hpp"
#include "swelldem/workflow/option_words.hpp"

namespace swelldem::cli {
namespace {

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& e : v) s += (s.empty() ? "" : ", ") + e;
  return s;
}

}  // namespace

void add_input_options(CLI::App& cmd, ReadWords& args, const std::vector<std::string>& roles, const std::string& file,
                       const std::string& prefix) {
  const auto check_column = [roles](const std::string& spec) -> std::string {
    try {
      const auto m = io::parse_column_mapping(spec);
      if (std::find(roles.begin(), roles.end(), m.role) == roles.end())
        return "unknown role '" + m.role + "'; the roles are " + join(roles);
    } catch (const InputError&) {
      return "'" + spec + "': expected ROLE=HEADER or ROLE=HEADER:unit";
    }
    return "";
  };
  cmd.add_option("--" + prefix + "column", args.columns,
                 "map a column of the " + file + " to a role, ROLE=HEADER or ROLE=HEADER:unit (the unit when the "
                 "header has none; repeatable); roles: " + join(roles))
      ->expected(1)  // one mapping per --column, so a file after it is not taken for a mapping
      ->take_all()
      ->allow_extra_args(false)
      ->check(CLI::Validator(check_column, "ROLE=HEADER[:unit]"));
  cmd.add_option("--" + prefix + "header-row", args.header_row,
                 "line number of the names row of the " + file + " [default: the last line without a number above "
                 "the numbers]")
      ->check(CLI::Range(1L, 100000000L));
  cmd.add_option("--" + prefix + "delimiter", args.delimiter,
                 "cell separator of the " + file + ": ',', ';' or tab [default: detected]")
      ->check(CLI::Validator(
          [](const std::string& s) { return separator_of(s) != 0 ? std::string() : "expected ',', ';' or tab"; },
          "SEP"));
  cmd.add_option("--" + prefix + "decimal", args.decimal,
                 "decimal mark of the " + file + ": '.' or ',' [default: '.' with ',' separators; either, not mixed, "
                 "with ';' or tab]")
      ->check(CLI::Validator([](const std::string& s) { return s == "." || s == "," ? "" : "expected '.' or ','"; },
                             "MARK"));
}

void add_logger_options(CLI::App& cmd, double& t0_h, double& h0_mm) {
  cmd.add_option("--t0-h", t0_h,
                 "swelling start on the measured file's time axis, in hours: readings before it are left out of the "
                 "comparison (shown in the figure), time is counted from it, and a height or settlement reading "
                 "there is h0's")
      ->capture_default_str()
      ->check(non_negative());
  cmd.add_option("--h0-mm", h0_mm,
                 "sample height at the swelling start, mm: needed with a settlement/dial or swell column [default: "
                 "none]")
      ->check(positive());
}

LoggerOptions logger_options(double t0_h, double h0_mm) { return {t0_h * 3600.0, h0_mm * 1e-3}; }

}  // namespace swelldem::cli
