// io/clock_stamp.hpp — a logger's clock stamps (ISO 8601 date-times) as elapsed seconds.
//
// An oedometer logger often writes the wall-clock time of each reading
// instead of the time elapsed: `2026-03-01T10:15:30`, or with a space for the
// T, without seconds, with a fraction of a second (after `.` or `,`), with `Z` or an offset
// `+02:00` / `+0200`. A stamp is read in the fixed ISO 8601 shape (four-digit
// year, two-digit month, day, hour, minute and second; the calendar itself —
// month lengths, leap years — checked by Howard Hinnant's date library, the
// C++20 <chrono> calendar before libstdc++ has it). Stamps with a zone are
// taken to UTC, so a logger that crosses a change of offset still counts true
// elapsed time; stamps without one are read as one local clock. A column may
// not mix the two (their difference would be unknown by the zone's offset).
#pragma once

#include <chrono>
#include <optional>
#include <string_view>

namespace swelldem::io {

struct ClockStamp {
  std::chrono::sys_time<std::chrono::nanoseconds> time;  // UTC when zoned; the clock's own reading otherwise
  bool zoned = false;                                    // the stamp carried `Z` or an offset
};

// The stamp `text` stands for (surrounding spaces ignored), or nullopt when it
// is not an ISO 8601 date-time of the shape above or names no real time
// (2026-02-30, 25:00).
std::optional<ClockStamp> parse_clock_stamp(std::string_view text);

// Seconds from `from` to `to` (nanoseconds counted exactly, then one rounding to double).
double seconds_between(const ClockStamp& from, const ClockStamp& to);

}  // namespace swelldem::io
