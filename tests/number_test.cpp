// Tests for include/swelldem/io/number.hpp: the one conversion of every number a user gives.
#include "swelldem/io/number.hpp"

#include <limits>

#include <gtest/gtest.h>

namespace swelldem::io {
namespace {

TEST(Number, RealsAreWholeFiniteAndWithinTheBounds) {
  EXPECT_EQ(to_real("1.5"), 1.5);
  EXPECT_EQ(to_real("+2e3"), 2e3);
  EXPECT_EQ(to_real("0"), 0.0);
  EXPECT_EQ(to_real("-1e30"), -1e30);
  std::string why;
  for (const char* bad : {"", "1.5x", "abc", "1,5", "nan", "inf", "-inf"}) {
    EXPECT_FALSE(to_real(bad, &why)) << bad;
    EXPECT_FALSE(why.empty());
  }
  EXPECT_FALSE(to_real("1e308", &why));
  EXPECT_NE(why.find("at most 1e+30"), std::string::npos) << why;
  EXPECT_FALSE(to_real("1e999", &why));  // beyond a double
  EXPECT_NE(why.find("beyond what a double holds"), std::string::npos) << why;
  EXPECT_FALSE(to_real("1e-400", &why));  // would read as 0
  EXPECT_NE(why.find("would read as 0"), std::string::npos) << why;
  EXPECT_EQ(to_real("1e-31"), 1e-31);
  EXPECT_FALSE(real_problem(std::numeric_limits<double>::quiet_NaN()).value().empty());
}

TEST(Number, IntegersLieInTheirDestinationsRange) {
  std::string why;
  EXPECT_EQ(to_integer("42", 1, 100), 42);
  EXPECT_FALSE(to_integer("9223372036854775808", 0, 100, &why));
  EXPECT_NE(why.find("from 0 to 100"), std::string::npos) << why;
  EXPECT_FALSE(to_integer("101", 0, 100));
  EXPECT_FALSE(to_integer("1.5", 0, 100));
  EXPECT_FALSE(to_integer("1e3", 0, 10000));
  EXPECT_EQ(to_unsigned("18446744073709551615", std::numeric_limits<std::uint64_t>::max()),
            std::numeric_limits<std::uint64_t>::max());
  EXPECT_FALSE(to_unsigned("-1", std::numeric_limits<std::uint64_t>::max(), &why));  // a seed never wraps
  EXPECT_NE(why.find("from 0 to"), std::string::npos) << why;
  EXPECT_FALSE(to_unsigned("18446744073709551616", std::numeric_limits<std::uint64_t>::max()));
}

}  // namespace
}  // namespace swelldem::io
