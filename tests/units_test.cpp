// Tests for include/swelldem/io/units.hpp: the units a lab file may write.
#include "swelldem/io/units.hpp"

#include <gtest/gtest.h>

namespace swelldem::io {
namespace {

TEST(Units, SpellingsAreCaseSensitiveAndMicroHasThreeForms) {
  EXPECT_TRUE(is_known_unit("mN"));
  EXPECT_FALSE(is_known_unit("MN"));
  for (const Unit& u : kLengthUnits) {
    if (u.canonical == "um") {
      EXPECT_DOUBLE_EQ(u.to_si, 1e-6) << u.spelling;
    }
  }
  EXPECT_TRUE(is_known_unit("um"));
  EXPECT_TRUE(is_known_unit("\xC2\xB5m"));  // micro sign
  EXPECT_TRUE(is_known_unit("\xCE\xBCm"));  // Greek mu
  EXPECT_FALSE(is_known_unit("kN"));
}

TEST(Units, ListsForMessages) {
  EXPECT_EQ(unit_list(kForceUnits), "N or mN");
  EXPECT_EQ(unit_list(kTimeUnits), "s, min or h");
}

}  // namespace
}  // namespace swelldem::io
