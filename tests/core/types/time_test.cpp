#include "armap/types/time.hpp"

#include <ctime>

#include <gtest/gtest.h>

namespace armap {
namespace {

TEST(Time, UtcRoundTripMatchesTimegm) {
  // Compare against the C library's timegm on a spread of instants, leap days included.
  for (std::int64_t secs : {0LL, 951782400LL /*2000-02-29*/, 1483228800LL /*2017-01-01*/, 1778578200LL,
                            4102444800LL /*2100-01-01*/, 1709164800LL}) {
    const TstUs tst = secs * kUsPerSecond + 123456;
    const UtcDateTime u = utc_from_tst(tst);
    std::tm tm{};
    tm.tm_year = u.year - 1900;
    tm.tm_mon = u.month - 1;
    tm.tm_mday = u.day;
    tm.tm_hour = u.hour;
    tm.tm_min = u.minute;
    tm.tm_sec = u.second;
    EXPECT_EQ(timegm(&tm), secs);
    EXPECT_EQ(u.microsecond, 123456);
    EXPECT_EQ(tst_from_utc(u), tst);
  }
}

TEST(Time, NegativeTimesFloorCorrectly) {
  const UtcDateTime u = utc_from_tst(-1);
  EXPECT_EQ(u.year, 1969);
  EXPECT_EQ(u.month, 12);
  EXPECT_EQ(u.day, 31);
  EXPECT_EQ(u.second, 59);
  EXPECT_EQ(u.microsecond, 999999);
}

TEST(Time, Iso8601) { EXPECT_EQ(format_iso8601(1483228800LL * kUsPerSecond + 5), "2017-01-01T00:00:00.000005Z"); }

TEST(Time, SecondConversionsRound) {
  EXPECT_EQ(seconds_to_tst(1.0000005), 1000001);
  EXPECT_EQ(seconds_to_host(-0.5e-9), -1);
}

}  // namespace
}  // namespace armap
