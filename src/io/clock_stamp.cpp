#include "swelldem/io/clock_stamp.hpp"

#include <cctype>
#include <sstream>
#include <string>

// GCC 12 sees a use of an uninitialised seconds field inside date::parse's
// rounding when it inlines it at -O2 (a false positive in the library's code,
// not in ours): silenced for this file alone.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <date/date.h>

namespace swelldem::io {
namespace {

bool digits(std::string_view s, std::size_t from, std::size_t count) {
  if (s.size() < from + count) return false;
  for (std::size_t i = from; i < from + count; ++i)
    if (!std::isdigit(static_cast<unsigned char>(s[i]))) return false;
  return true;
}

// The fixed widths ISO 8601 asks for (the library alone would take 2026-3-1 and 10:15:3):
// "YYYY-MM-DD?hh:mm" with ? a T or a space, then ":ss" and a fraction (after a point or a comma),
// or nothing; returns
// where the zone begins (npos: not a stamp).
std::size_t zone_start(std::string_view s) {
  const bool date_time = digits(s, 0, 4) && s.size() >= 16 && s[4] == '-' && digits(s, 5, 2) && s[7] == '-' &&
                         digits(s, 8, 2) && (s[10] == 'T' || s[10] == ' ') && digits(s, 11, 2) && s[13] == ':' &&
                         digits(s, 14, 2);
  if (!date_time) return std::string_view::npos;
  std::size_t i = 16;
  if (i < s.size() && s[i] == ':') {
    if (!digits(s, 17, 2)) return std::string_view::npos;
    i = 19;
    if (i < s.size() && (s[i] == '.' || s[i] == ',')) {
      if (!digits(s, 20, 1)) return std::string_view::npos;
      for (++i; i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]));) ++i;
    }
  }
  return i;
}

// The zone: "" (none), "Z", or an offset ±hh:mm / ±hhmm / ±hh.
bool zone_shape(std::string_view z) {
  if (z.empty() || z == "Z") return true;
  if (z[0] != '+' && z[0] != '-') return false;
  return (z.size() == 3 && digits(z, 1, 2)) || (z.size() == 5 && digits(z, 1, 4)) ||
         (z.size() == 6 && digits(z, 1, 2) && z[3] == ':' && digits(z, 4, 2));
}

}  // namespace

std::optional<ClockStamp> parse_clock_stamp(std::string_view text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front()))) text.remove_prefix(1);
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.remove_suffix(1);
  const std::size_t z = zone_start(text);
  if (z == std::string_view::npos || !zone_shape(text.substr(z))) return std::nullopt;
  std::string local(text.substr(0, z));
  local[10] = 'T';
  if (local.size() > 19) local[19] = '.';  // ISO 8601 allows a decimal comma in the seconds
  const std::string_view zone = text.substr(z);
  const bool seconds = local.size() > 16;
  std::istringstream in(local + (zone.empty() || zone == "Z" ? std::string() : std::string(zone)));
  date::local_time<std::chrono::nanoseconds> t;
  std::chrono::minutes offset{0};
  const std::string format = std::string(seconds ? "%Y-%m-%dT%H:%M:%S" : "%Y-%m-%dT%H:%M") +
                             (zone.size() == 5 ? "%z" : zone.size() > 1 ? "%Ez" : "");
  in >> date::parse(format, t, offset);
  if (in.fail() || in.peek() != std::char_traits<char>::eof()) return std::nullopt;
  return ClockStamp{std::chrono::sys_time<std::chrono::nanoseconds>(t.time_since_epoch() - offset), !zone.empty()};
}

double seconds_between(const ClockStamp& from, const ClockStamp& to) {
  return static_cast<double>((to.time - from.time).count()) / 1e9;
}

}  // namespace swelldem::io

#pragma GCC diagnostic pop
