// Hand-built RS-16 payloads for the tests, written from sensors.md §1.2 and §1.5 byte tables (not
// from the simulator's encoders): every field the decoders read can be set and then broken.
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <vector>

namespace armap::robosense::test {

inline void put_be16(std::vector<std::uint8_t>& b, std::size_t at, unsigned v) {
  b[at] = static_cast<std::uint8_t>(v >> 8);
  b[at + 1] = static_cast<std::uint8_t>(v);
}
inline void put_be32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (24 - 8 * i));
}
inline unsigned get_be16(const std::uint8_t* p) { return (static_cast<unsigned>(p[0]) << 8) | p[1]; }

struct TestTime {
  int year = 2026, month = 5, day = 12, hour = 9, minute = 30, second = 0, ms = 0, us = 0;
};

inline void put_time(std::vector<std::uint8_t>& b, std::size_t at, const TestTime& t) {
  b[at + 0] = static_cast<std::uint8_t>(t.year - 2000);
  b[at + 1] = static_cast<std::uint8_t>(t.month);
  b[at + 2] = static_cast<std::uint8_t>(t.day);
  b[at + 3] = static_cast<std::uint8_t>(t.hour);
  b[at + 4] = static_cast<std::uint8_t>(t.minute);
  b[at + 5] = static_cast<std::uint8_t>(t.second);
  put_be16(b, at + 6, static_cast<unsigned>(t.ms));
  put_be16(b, at + 8, static_cast<unsigned>(t.us));
}

// An MSOP packet: blocks at azimuth first_az + k * step (wrapped), every channel at `distance`
// (raw units) with reflectivity = channel index.
inline std::vector<std::uint8_t> make_msop(unsigned first_az_cdeg, unsigned step_cdeg, unsigned distance_raw,
                                           std::uint32_t sequence, const TestTime& t = {}) {
  std::vector<std::uint8_t> b(1248, 0);
  const std::uint8_t magic[8] = {0x55, 0xAA, 0x05, 0x0A, 0x5A, 0xA5, 0x50, 0xA0};
  std::memcpy(b.data(), magic, 8);
  put_time(b, 20, t);
  b[30] = 0x01;
  b[38] = 0xA8;  // 69.3125 degC as in the real capture
  b[39] = 0x22;
  for (std::size_t k = 0; k < 12; ++k) {
    const std::size_t o = 42 + 100 * k;
    b[o] = 0xFF;
    b[o + 1] = 0xEE;
    put_be16(b, o + 2, (first_az_cdeg + step_cdeg * k) % 36000);
    for (std::size_t c = 0; c < 32; ++c) {
      put_be16(b, o + 4 + 3 * c, distance_raw);
      b[o + 4 + 3 * c + 2] = static_cast<std::uint8_t>(c);
    }
  }
  put_be32(b, 1242, sequence);
  b[1246] = 0x00;
  b[1247] = 0xFF;
  return b;
}

inline void set_channel(std::vector<std::uint8_t>& b, int block, int channel, unsigned raw, std::uint8_t refl) {
  const std::size_t o = 42 + 100 * static_cast<std::size_t>(block) + 4 + 3 * static_cast<std::size_t>(channel);
  put_be16(b, o, raw);
  b[o + 2] = refl;
}
inline void set_block_azimuth(std::vector<std::uint8_t>& b, int block, unsigned az) {
  put_be16(b, 42 + 100 * static_cast<std::size_t>(block) + 2, az);
}

// The real unit's DIFOP angles (rs16-washing-house SOURCE.md), 0.0001 deg magnitudes.
inline constexpr std::array<std::uint32_t, 16> kRealPitch = {150094, 130038, 109997, 90030, 70016, 50006, 29874, 10026,
                                                             149994, 130038, 109997, 90030, 69980, 50006, 29946, 10026};

inline std::vector<std::uint8_t> make_difop(std::uint8_t return_mode = 0x01, std::uint8_t gps_status = 0x07,
                                            const std::array<std::uint32_t, 16>& pitch = kRealPitch,
                                            const TestTime& t = {}) {
  std::vector<std::uint8_t> b(1248, 0);
  const std::uint8_t magic[8] = {0xA5, 0xFF, 0x00, 0x5A, 0x11, 0x11, 0x55, 0x55};
  std::memcpy(b.data(), magic, 8);
  put_be16(b, 8, 600);
  const std::uint8_t ips[8] = {192, 168, 1, 200, 192, 168, 1, 102};
  std::memcpy(b.data() + 10, ips, 8);
  const std::uint8_t mac[6] = {0x40, 0x2c, 0x76, 0x8c, 0x6f, 0x28};
  std::memcpy(b.data() + 18, mac, 6);
  put_be16(b, 24, 6699);
  put_be16(b, 26, 6699);
  put_be16(b, 28, 7788);
  put_be16(b, 30, 7788);
  put_be16(b, 34, 36000);
  const std::uint8_t top[5] = {0x06, 0x30, 0x00, 0x54, 0x00};
  std::memcpy(b.data() + 40, top, 5);
  b[300] = return_mode;
  put_time(b, 303, t);
  b[357] = gps_status;
  put_be16(b, 373, 3598);
  const char gprmc[] = "$GPRMC,093000.00,A,4807.038,N,01131.000,E,0.0,0.0,120526,,,A*6A\r\n";
  std::memcpy(b.data() + 382, gprmc, sizeof gprmc - 1);
  for (std::size_t i = 0; i < 16; ++i) {
    b[1165 + 3 * i] = static_cast<std::uint8_t>(pitch[i] >> 16);
    b[1165 + 3 * i + 1] = static_cast<std::uint8_t>(pitch[i] >> 8);
    b[1165 + 3 * i + 2] = static_cast<std::uint8_t>(pitch[i]);
  }
  b[1246] = 0x0F;
  b[1247] = 0xF0;
  return b;
}

}  // namespace armap::robosense::test
