#include "swelldem/io/number.hpp"

#include <charconv>
#include <cmath>

#include <fmt/format.h>

namespace swelldem::io {
namespace {

std::string_view without_plus(std::string_view text) {
  return !text.empty() && text.front() == '+' ? text.substr(1) : text;
}

template <class T>
std::optional<T> fail(std::string* problem, std::string why) {
  if (problem != nullptr) *problem = std::move(why);
  return std::nullopt;
}

}  // namespace

std::optional<std::string> real_problem(double v) {
  if (!std::isfinite(v)) return "expected a finite number, got " + std::string(std::isnan(v) ? "NaN" : "an infinity");
  if (std::fabs(v) > kLargestMagnitude)
    return fmt::format("expected a number of magnitude at most {:g}, got {:.6g}", kLargestMagnitude, v);
  return std::nullopt;
}

std::optional<double> to_real(std::string_view text, std::string* problem) {
  const std::string_view t = without_plus(text);
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || ptr != t.data() + t.size() || (ec != std::errc() && ec != std::errc::result_out_of_range))
    return fail<double>(problem, "expected a number");
  if (ec == std::errc::result_out_of_range)
    return fail<double>(problem, fmt::format("expected a number of magnitude at most {:g}, got one beyond what a "
                                             "double holds (too large, or so small that it would read as 0)",
                                             kLargestMagnitude));
  if (const auto why = real_problem(v)) return fail<double>(problem, *why);
  return v;
}

std::optional<std::int64_t> to_integer(std::string_view text, std::int64_t lo, std::int64_t hi, std::string* problem) {
  const std::string_view t = without_plus(text);
  std::int64_t v = 0;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || ptr != t.data() + t.size() || (ec != std::errc() && ec != std::errc::result_out_of_range))
    return fail<std::int64_t>(problem, "expected a whole number");
  if (ec == std::errc::result_out_of_range || v < lo || v > hi)
    return fail<std::int64_t>(problem, fmt::format("expected a whole number from {} to {}", lo, hi));
  return v;
}

std::optional<std::uint64_t> to_unsigned(std::string_view text, std::uint64_t hi, std::string* problem) {
  const std::string_view t = without_plus(text);
  if (!t.empty() && t.front() == '-') return fail<std::uint64_t>(problem, fmt::format("expected a whole number from 0 to {}", hi));
  std::uint64_t v = 0;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || ptr != t.data() + t.size() || (ec != std::errc() && ec != std::errc::result_out_of_range))
    return fail<std::uint64_t>(problem, "expected a whole number");
  if (ec == std::errc::result_out_of_range || v > hi)
    return fail<std::uint64_t>(problem, fmt::format("expected a whole number from 0 to {}", hi));
  return v;
}

}  // namespace swelldem::io
