#include "armap/types/time.hpp"

#include <cmath>
#include <cstdio>

namespace armap {
namespace {

// Days since 1970-01-01 for a proleptic Gregorian date (Howard Hinnant's civil algorithm); exact
// for every year and free of the C library's time zone state.
std::int64_t days_from_civil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2 ? 1 : 0;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const auto yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3u : 9u)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

void civil_from_days(std::int64_t z, int& year, int& month, int& day) {
  z += 719468;
  const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const auto doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const std::int64_t y = static_cast<std::int64_t>(yoe) + era * 400;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  day = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
  month = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  year = static_cast<int>(y + (month <= 2 ? 1 : 0));
}

std::int64_t floor_div(std::int64_t a, std::int64_t b) {
  std::int64_t q = a / b;
  if ((a % b != 0) && ((a < 0) != (b < 0))) --q;
  return q;
}

}  // namespace

TstUs seconds_to_tst(double seconds) { return static_cast<TstUs>(std::llround(seconds * 1e6)); }
HostNs seconds_to_host(double seconds) { return static_cast<HostNs>(std::llround(seconds * 1e9)); }

UtcDateTime utc_from_tst(TstUs tst_us) {
  const std::int64_t secs = floor_div(tst_us, kUsPerSecond);
  const std::int64_t days = floor_div(secs, 86400);
  const std::int64_t sod = secs - days * 86400;
  UtcDateTime utc;
  civil_from_days(days, utc.year, utc.month, utc.day);
  utc.hour = static_cast<int>(sod / 3600);
  utc.minute = static_cast<int>((sod % 3600) / 60);
  utc.second = static_cast<int>(sod % 60);
  utc.microsecond = static_cast<int>(tst_us - secs * kUsPerSecond);
  return utc;
}

TstUs tst_from_utc(const UtcDateTime& utc) {
  const std::int64_t days = days_from_civil(utc.year, static_cast<unsigned>(utc.month), static_cast<unsigned>(utc.day));
  const std::int64_t secs = days * 86400 + utc.hour * 3600 + utc.minute * 60 + utc.second;
  return secs * kUsPerSecond + utc.microsecond;
}

std::string format_iso8601(TstUs tst_us) {
  const UtcDateTime u = utc_from_tst(tst_us);
  char buf[40];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%06dZ", u.year, u.month, u.day, u.hour, u.minute,
                u.second, u.microsecond);
  return buf;
}

}  // namespace armap
