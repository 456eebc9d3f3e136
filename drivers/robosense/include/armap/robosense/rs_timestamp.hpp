// The 10-byte RSTimestampYMD of MSOP bytes 20..29 and DIFOP bytes 303..312 (sensors.md §1.2):
// year-2000, month, day, hour, minute, second (one byte each), then ms and µs as u16 BE.
// Converted with armap::tst_from_utc (exact civil-date arithmetic), never mktime: rs_driver's
// mktime reads the fields as local time (rs_driver issue #29, sensors.md §1.6).
#pragma once

#include <array>
#include <cstdint>

#include "armap/types/time.hpp"

namespace armap::robosense {

struct RsTimestamp {
  UtcDateTime utc;
  TstUs tst_us = 0;  // µs since the Unix epoch of the fields read as UTC
};

// False when a field is out of range (month 0 or 13, day 31 in April, second 60, ms or µs > 999),
// which is what a corrupt or foreign packet looks like; `out` is then unspecified.
bool parse_rs_timestamp(const std::uint8_t* bytes, RsTimestamp& out);

// The same 10 bytes for a TST (µs since the Unix epoch, written as UTC: exact civil-date
// arithmetic, armap::utc_from_tst). Years 2000..2255 fit the year byte.
std::array<std::uint8_t, 10> encode_rs_timestamp(TstUs tst_us);

// MSOP bytes 38..39 (rs_driver parseTempInLe, sensors.md §1.2): byte 38 bits 7..3 are the low
// 5 bits, byte 39 bit 7 the sign and bits 6..0 the high 7 bits; LSB 0.0625 degC.
double parse_rs_temperature_c(const std::uint8_t* bytes);

}  // namespace armap::robosense
