// report/json_number.hpp — a number of a JSON report, or null where it is not finite.
//
// JSON has no NaN or infinity. A quantity that a run leaves undefined (NaN) or that overflows is
// written as null, through this one conversion, so that every report file says null in the same
// cases.
//
// Usage:
//   j["r2"] = swelldem::report::number_or_null(r.r2);
#pragma once

#include <cmath>

#include <nlohmann/json.hpp>

namespace swelldem::report {

inline nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace swelldem::report
