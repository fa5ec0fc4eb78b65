// Tests of io/clock_stamp.hpp: ISO 8601 date-times as a logger writes them.
#include "swelldem/io/clock_stamp.hpp"

#include <gtest/gtest.h>

#include <string>

namespace swelldem::io {
namespace {

double between(const std::string& a, const std::string& b) {
  const auto x = parse_clock_stamp(a), y = parse_clock_stamp(b);
  EXPECT_TRUE(x.has_value()) << a;
  EXPECT_TRUE(y.has_value()) << b;
  return x && y ? seconds_between(*x, *y) : -1.0;
}

TEST(ClockStamp, EveryWrittenFormOfTheSameMomentIsTheSameTime) {
  const auto t = parse_clock_stamp("2026-03-01T10:15:30");
  ASSERT_TRUE(t.has_value());
  EXPECT_FALSE(t->zoned);
  for (const char* s : {"2026-03-01 10:15:30", "  2026-03-01T10:15:30.000 ", "2026-03-01T10:15:30,0"})
    EXPECT_EQ(parse_clock_stamp(s)->time, t->time) << s;
  EXPECT_EQ(between("2026-03-01T10:15", "2026-03-01T10:15:30"), 30.0);  // without seconds: :00
}

TEST(ClockStamp, ZonesAreTakenToUtc) {
  const auto utc = parse_clock_stamp("2026-03-01T10:15:30Z");
  ASSERT_TRUE(utc.has_value());
  EXPECT_TRUE(utc->zoned);
  for (const char* s : {"2026-03-01T12:15:30+02:00", "2026-03-01T12:15:30+0200", "2026-03-01T12:15:30+02",
                        "2026-03-01T08:45:30-01:30"})
    EXPECT_EQ(parse_clock_stamp(s)->time, utc->time) << s;
  // a logger crossing a change of offset (summer time) still counts true elapsed time
  EXPECT_EQ(between("2026-03-29T01:59:00+01:00", "2026-03-29T03:01:00+02:00"), 120.0);
}

TEST(ClockStamp, ElapsedSecondsAcrossDaysMonthsAndLeapDaysWithFractions) {
  EXPECT_EQ(between("2026-03-01T23:59:59.5", "2026-03-02T00:00:00.25"), 0.75);
  EXPECT_EQ(between("2028-02-28T12:00", "2028-03-01T12:00"), 2 * 86400.0);  // 2028 is a leap year
  EXPECT_EQ(between("2026-02-28T12:00", "2026-03-01T12:00"), 86400.0);
  EXPECT_EQ(between("2026-12-31T23:00:00", "2027-01-01T01:30:00"), 9000.0);
  EXPECT_EQ(between("2026-03-01T10:00:00", "2026-03-01T10:00:00.000000001"), 1e-9);
}

TEST(ClockStamp, WhatIsNotAnIsoDateTimeIsRefused) {
  for (const char* s : {"", "12.5", "2026-03-01", "2026-3-1T10:15:30", "2026-03-01T10:15:3", "2026-03-01X10:15:30",
                        "2026-02-30T10:15:30", "2026-03-01T25:15:30", "2026-03-01T10:61", "2026-03-01T10:15:30.",
                        "2026-03-01T10:15:30+2", "2026-03-01T10:15:30 Z", "2026-03-01T10:15:30+02:0",
                        "01/03/2026 10:15:30", "2026-03-01T10:15:30UTC"})
    EXPECT_FALSE(parse_clock_stamp(s).has_value()) << s;
}

}  // namespace
}  // namespace swelldem::io
