// io/number.hpp — the one conversion of every number a user gives.
//
// A number reaches swelldem as text: a table cell, a command-line option, a
// `--set` or scene value, a --fix. Each is converted here, and the same rules
// hold for all of them (docs/limits.md, "Numbers"):
// - the whole text is the number (no trailing text), written as C++ reads a
//   double (from_chars) or a decimal integer;
// - a real is finite and of magnitude at most kLargestMagnitude (1e30). No
//   quantity swelldem handles comes near it in any unit it reads, and below it
//   every square, product and sum the fits and the DEM form stays finite: a
//   huge finite value (1e308) would otherwise overflow deep inside a solver;
// - a text beyond what a double holds is refused, at either end: 1e999, and
//   1e-400, which would silently read as 0;
// - an integer lies in the range of its destination (a seed never wraps, a
//   negative count is not read as a large unsigned one).
// A refusal is a sentence saying what was expected and what was found,
// without the text itself: each caller adds where the text came from
// (file:line:column, the option, the scene key).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace swelldem::io {

inline constexpr double kLargestMagnitude = 1e30;

// Why `v` may not be used (not finite, of magnitude above kLargestMagnitude), or nullopt.
std::optional<std::string> real_problem(double v);

// Text to a real, point as the decimal mark, a leading '+' allowed. Returns why not in `problem`.
std::optional<double> to_real(std::string_view text, std::string* problem = nullptr);

// Text to an integer in [lo, hi] (decimal digits, an optional sign).
std::optional<std::int64_t> to_integer(std::string_view text, std::int64_t lo, std::int64_t hi,
                                       std::string* problem = nullptr);
// The same for an unsigned destination (a seed): a sign is refused.
std::optional<std::uint64_t> to_unsigned(std::string_view text, std::uint64_t hi, std::string* problem = nullptr);

}  // namespace swelldem::io
