#include "swelldem/io/units.hpp"

namespace swelldem::io {

bool is_known_unit(std::string_view spelling) {
  for (const auto list : {std::span<const Unit>(kLengthUnits), std::span<const Unit>(kForceUnits),
                          std::span<const Unit>(kTimeUnits), std::span<const Unit>(kFractionUnits),
                          std::span<const Unit>(kPercentUnits)})
    for (const Unit& u : list)
      if (u.spelling == spelling) return true;
  return false;
}

std::string unit_list(std::span<const Unit> units) {
  std::string s;
  for (std::size_t i = 0; i < units.size(); ++i) {
    if (i > 0) s += (i + 1 == units.size()) ? " or " : ", ";
    s += units[i].spelling;
  }
  return s;
}

}  // namespace swelldem::io
