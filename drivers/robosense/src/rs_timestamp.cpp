#include "armap/robosense/rs_timestamp.hpp"

#include "armap/io/byte_order.hpp"

namespace armap::robosense {

namespace {

bool leap_year(int year) { return (year % 4 == 0 && year % 100 != 0) || year % 400 == 0; }

int days_in_month(int year, int month) {
  static constexpr int kDays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  return kDays[month - 1] + ((month == 2 && leap_year(year)) ? 1 : 0);
}

}  // namespace

bool parse_rs_timestamp(const std::uint8_t* bytes, RsTimestamp& out) {
  UtcDateTime& u = out.utc;
  u.year = 2000 + bytes[0];
  u.month = bytes[1];
  u.day = bytes[2];
  u.hour = bytes[3];
  u.minute = bytes[4];
  u.second = bytes[5];
  const int ms = io::load_be16(bytes + 6);
  const int us = io::load_be16(bytes + 8);
  // RS-16 has no leap-second representation (its clock counts from GPRMC whole seconds), so 60 is
  // as invalid as 61.
  if (u.month < 1 || u.month > 12 || u.day < 1 || u.day > days_in_month(u.year, u.month) || u.hour > 23 ||
      u.minute > 59 || u.second > 59 || ms > 999 || us > 999) {
    return false;
  }
  u.microsecond = ms * 1000 + us;
  out.tst_us = tst_from_utc(u);
  return true;
}

std::array<std::uint8_t, 10> encode_rs_timestamp(TstUs tst_us) {
  const UtcDateTime utc = utc_from_tst(tst_us);
  std::array<std::uint8_t, 10> out{};
  out[0] = static_cast<std::uint8_t>(utc.year - 2000);
  out[1] = static_cast<std::uint8_t>(utc.month);
  out[2] = static_cast<std::uint8_t>(utc.day);
  out[3] = static_cast<std::uint8_t>(utc.hour);
  out[4] = static_cast<std::uint8_t>(utc.minute);
  out[5] = static_cast<std::uint8_t>(utc.second);
  io::store_be16(&out[6], static_cast<std::uint16_t>(utc.microsecond / 1000));
  io::store_be16(&out[8], static_cast<std::uint16_t>(utc.microsecond % 1000));
  return out;
}

double parse_rs_temperature_c(const std::uint8_t* bytes) {
  const int low5 = bytes[0] >> 3;
  const int high7 = bytes[1] & 0x7F;
  const int magnitude = (high7 << 5) | low5;
  return ((bytes[1] & 0x80) ? -magnitude : magnitude) * 0.0625;
}

}  // namespace armap::robosense
