// io/units.hpp — the units a lab file may write, and their factor to SI.
//
// SI inside, converted once at the file boundary: a column's unit (from its
// name, its brackets or a units row) is looked up here and its values are
// multiplied by `to_si` when read. The lists are short on purpose: a unit
// that is not listed is refused, never guessed. Spellings are case-sensitive
// (mN is not MN); "um", "µm" (micro sign) and "μm" (Greek mu) are the same.
#pragma once

#include <span>
#include <string>
#include <string_view>

namespace swelldem::io {

struct Unit {
  std::string_view spelling;   // as a file writes it: "µm"
  double to_si;                // factor to SI: 1e-6
  std::string_view canonical;  // swelldem's spelling in column names and outputs: "um"
};

inline constexpr Unit kLengthUnits[] = {
    {"m", 1.0, "m"}, {"mm", 1e-3, "mm"}, {"um", 1e-6, "um"}, {"\xC2\xB5m", 1e-6, "um"}, {"\xCE\xBCm", 1e-6, "um"}};
inline constexpr Unit kForceUnits[] = {{"N", 1.0, "N"}, {"mN", 1e-3, "mN"}};
inline constexpr Unit kTimeUnits[] = {{"s", 1.0, "s"}, {"min", 60.0, "min"}, {"h", 3600.0, "h"}};
// A fraction (water content x, Δh/h0): no unit, or one of these.
inline constexpr Unit kFractionUnits[] = {{"-", 1.0, ""}, {"1", 1.0, ""}, {"fraction", 1.0, ""}};
inline constexpr Unit kPercentUnits[] = {{"%", 0.01, "percent"}, {"percent", 0.01, "percent"}};

// True when `spelling` is one of the units above.
bool is_known_unit(std::string_view spelling);

// "N or mN"; the spellings of the list, for messages.
std::string unit_list(std::span<const Unit> units);

}  // namespace swelldem::io
