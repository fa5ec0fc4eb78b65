#include "swelldem/error.hpp"

#include <fmt/format.h>

namespace swelldem {

std::string format_location(const Location& where) {
  std::string s = where.file;
  if (where.line > 0) s += fmt::format(":{}", where.line);
  if (where.column > 0) s += fmt::format(":{}", where.column);
  if (!where.column_name.empty()) s += fmt::format(" (column '{}')", where.column_name);
  return s;
}

InputError::InputError(const std::string& message) : std::runtime_error(message) {}

InputError::InputError(const Location& where, const std::string& message)
    : std::runtime_error(format_location(where) + ": " + message), where_(where) {}

}  // namespace swelldem
