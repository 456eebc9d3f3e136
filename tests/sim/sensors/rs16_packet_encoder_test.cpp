// Every field of encode_msop / encode_difop / make_gprmc, decoded here per sensors.md §1.2, §1.5.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "armap/types/time.hpp"
#include "armap/sim/sensors/rs16_packet_encoder.hpp"
#include "test_bytes.hpp"

namespace armap::sim {
namespace {

using test::be16;
using test::be24;
using test::be32;

// 2026-05-12T09:30:15.123456Z
TstUs example_tst() {
  UtcDateTime u;
  u.year = 2026, u.month = 5, u.day = 12, u.hour = 9, u.minute = 30, u.second = 15;
  u.microsecond = 123456;
  return tst_from_utc(u);
}

void expect_time_field(const std::uint8_t* p) {
  EXPECT_EQ(p[0], 26);
  EXPECT_EQ(p[1], 5);
  EXPECT_EQ(p[2], 12);
  EXPECT_EQ(p[3], 9);
  EXPECT_EQ(p[4], 30);
  EXPECT_EQ(p[5], 15);
  EXPECT_EQ(be16(p + 6), 123);
  EXPECT_EQ(be16(p + 8), 456);
}

// ros_rslidar computeTemperature(), written out independently.
double decode_temperature(std::uint8_t b38, std::uint8_t b39) {
  const double magnitude = ((b39 & 0x7F) * 32 + (b38 >> 3)) * 0.0625;
  return (b39 & 0x80) ? -magnitude : magnitude;
}

Rs16MsopContent example_msop() {
  Rs16MsopContent c;
  c.header_tst_us = example_tst();
  c.temperature_c = 69.3;
  c.packet_index = 0x01020304;
  for (int b = 0; b < kRs16BlocksPerPacket; ++b) {
    c.blocks[b].azimuth_centideg = static_cast<std::uint16_t>(35990 + 40 * b);
    for (int ch = 0; ch < kRs16ChannelsPerBlock; ++ch) {
      c.blocks[b].channels[ch].distance = static_cast<std::uint16_t>(ch == 5 ? kRs16NoReturn : 1000 * b + ch);
      c.blocks[b].channels[ch].reflectivity = static_cast<std::uint8_t>(b + 7 * ch);
    }
  }
  return c;
}

TEST(Rs16Msop, HeaderMatchesTheRealUnitLayout) {
  const auto p = encode_msop(example_msop());
  ASSERT_EQ(p.size(), 1248u);
  const std::uint8_t magic[8] = {0x55, 0xAA, 0x05, 0x0A, 0x5A, 0xA5, 0x50, 0xA0};
  for (int i = 0; i < 8; ++i) EXPECT_EQ(p[i], magic[i]) << i;
  for (int i = 8; i < 20; ++i) EXPECT_EQ(p[i], 0) << i;
  expect_time_field(&p[20]);
  EXPECT_EQ(p[30], 0x01);
  for (int i = 31; i < 38; ++i) EXPECT_EQ(p[i], 0) << i;
  // Real unit: A8 22 (69.3 degC) and E8 23 beside it.
  EXPECT_EQ(p[38], 0xA8);
  EXPECT_EQ(p[39], 0x22);
  EXPECT_EQ(p[40], 0xE8);
  EXPECT_EQ(p[41], 0x23);
  EXPECT_NEAR(decode_temperature(p[38], p[39]), 69.3, 0.0625 / 2);
  EXPECT_EQ(be32(&p[1242]), 0x01020304u);
  EXPECT_EQ(p[1246], 0x00);
  EXPECT_EQ(p[1247], 0xFF);
}

TEST(Rs16Msop, BlocksAndChannels) {
  const auto p = encode_msop(example_msop());
  for (int b = 0; b < 12; ++b) {
    const std::uint8_t* blk = &p[42 + 100 * b];
    EXPECT_EQ(blk[0], 0xFF);
    EXPECT_EQ(blk[1], 0xEE);
    EXPECT_EQ(be16(blk + 2), (35990 + 40 * b) % 36000) << "azimuth wraps at 360 deg";
    for (int c = 0; c < 32; ++c) {
      EXPECT_EQ(be16(blk + 4 + 3 * c), c == 5 ? 0xFFFF : 1000 * b + c);
      EXPECT_EQ(blk[6 + 3 * c], b + 7 * c);
    }
  }
}

TEST(Rs16Msop, TemperatureFormat) {
  for (double t : {-40.0, -0.5, 0.0, 12.3125, 45.0, 69.3, 85.0}) {
    const auto b = encode_rs16_temperature(t);
    EXPECT_NEAR(decode_temperature(b[0], b[1]), t, 0.0625 / 2) << t;
    EXPECT_EQ(b[0] & 0x07, 0) << "low 3 bits unused, as on the real unit";
  }
  EXPECT_EQ(encode_rs16_temperature(-1.0)[1] & 0x80, 0x80);
}

TEST(Rs16Msop, TimeFieldIsUtcOfTst) {
  // 2017-01-01 00:03:19.450039 as in the real DIFOP, and a leap day.
  UtcDateTime u;
  u.year = 2017, u.month = 1, u.day = 1, u.hour = 0, u.minute = 3, u.second = 19, u.microsecond = 450039;
  const auto t = encode_rs16_time(tst_from_utc(u));
  const std::uint8_t real[10] = {0x11, 0x01, 0x01, 0x00, 0x03, 0x13, 0x01, 0xC2, 0x00, 0x27};
  for (int i = 0; i < 10; ++i) EXPECT_EQ(t[i], real[i]) << i;
  u.year = 2028, u.month = 2, u.day = 29, u.hour = 23, u.minute = 59, u.second = 59, u.microsecond = 999999;
  const auto l = encode_rs16_time(tst_from_utc(u));
  EXPECT_EQ(l[0], 28);
  EXPECT_EQ(l[1], 2);
  EXPECT_EQ(l[2], 29);
  EXPECT_EQ(l[5], 59);
  EXPECT_EQ(be16(&l[6]), 999);
  EXPECT_EQ(be16(&l[8]), 999);
}

Rs16DifopContent example_difop() {
  Rs16DifopContent d;
  d.rpm = 600;
  d.lidar_ip = {192, 168, 1, 201};
  d.host_ip = {192, 168, 1, 102};
  d.mac = {0x40, 0x2c, 0x76, 0x00, 0x00, 0x02};
  d.msop_port = 6700;
  d.difop_port = 7789;
  d.serial_number = {1, 2, 3, 4, 5, 6};
  d.time_tst_us = example_tst();
  d.gps_status = 0x07;
  d.real_time_rpm = 599.7;
  d.vertical_angles_deg = {-15.0094, -13.0038, -10.9997, -9.0030, -7.0016, -5.0006, -2.9874, -1.0026,
                           14.9994,  13.0038,  10.9997,  9.0030,  6.9980,  5.0006,  2.9946,  1.0026};
  d.gprmc = make_gprmc(example_tst());
  d.temperature_c = 69.3;
  return d;
}

TEST(Rs16Difop, EveryField) {
  const Rs16DifopContent d = example_difop();
  const auto p = encode_difop(d);
  const std::uint8_t magic[8] = {0xA5, 0xFF, 0x00, 0x5A, 0x11, 0x11, 0x55, 0x55};
  for (int i = 0; i < 8; ++i) EXPECT_EQ(p[i], magic[i]);
  EXPECT_EQ(be16(&p[8]), 600);
  EXPECT_EQ(p[10], 192);
  EXPECT_EQ(p[13], 201);
  EXPECT_EQ(p[17], 102);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(p[18 + i], d.mac[i]);
  EXPECT_EQ(be16(&p[24]), 6700);
  EXPECT_EQ(be16(&p[26]), 6700);
  EXPECT_EQ(be16(&p[28]), 7789);
  EXPECT_EQ(be16(&p[30]), 7789);
  EXPECT_EQ(be16(&p[32]), 0);
  EXPECT_EQ(be16(&p[34]), 36000);
  const std::uint8_t top[5] = {0x06, 0x30, 0x00, 0x54, 0x00};
  for (int i = 0; i < 5; ++i) EXPECT_EQ(p[40 + i], top[i]);
  EXPECT_EQ(p[45], 0x08);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(p[292 + i], i + 1);
  EXPECT_EQ(p[300], 0x01);
  expect_time_field(&p[303]);
  EXPECT_EQ(p[357], 0x07);
  EXPECT_EQ(be16(&p[373]), 3598) << "599.7 rpm * 6, like the real unit";
  // Temperatures in the DIFOP's byte order (real: 22 A8 23 E8).
  EXPECT_EQ(p[362], 0x22);
  EXPECT_EQ(p[363], 0xA8);
  EXPECT_EQ(p[364], 0x23);
  EXPECT_EQ(p[365], 0xE8);
  const std::string gprmc(reinterpret_cast<const char*>(&p[382]), d.gprmc.size());
  EXPECT_EQ(gprmc, d.gprmc);
  for (std::size_t i = 382 + d.gprmc.size(); i < 468; ++i) EXPECT_EQ(p[i], 0) << i;
  for (int i = 0; i < 16; ++i) {
    const double magnitude = be24(&p[1165 + 3 * i]) * 0.0001;
    const double angle = i < 8 ? -magnitude : magnitude;
    EXPECT_NEAR(angle, d.vertical_angles_deg[i], 1e-9) << i;
  }
  for (int i = 1213; i < 1246; ++i) EXPECT_EQ(p[i], 0xFF) << i;
  EXPECT_EQ(p[1246], 0x0F);
  EXPECT_EQ(p[1247], 0xF0);
}

TEST(Rs16Difop, RealUnitConstantBytes) {
  const auto p = encode_difop(example_difop());
  // Bytes the real unit sends that carry no field we model (shared/data/real/rs16-washing-house).
  EXPECT_EQ(p[36], 0x01);
  EXPECT_EQ(p[37], 0xFE);
  for (int i = 50; i < 290; ++i) EXPECT_EQ(p[i], 0) << i;
  EXPECT_EQ(p[290], 0x33);
  EXPECT_EQ(p[291], 0xC1);
  EXPECT_EQ(p[298], 0x00);
  EXPECT_EQ(p[299], 0x37);
  EXPECT_EQ(p[301], 0xFF);
  EXPECT_EQ(p[302], 0xFF);
  EXPECT_EQ(p[313], 0x0F);
  for (int i = 331; i < 357; ++i) EXPECT_EQ(p[i], 0) << i;
  for (int i = 468; i < 1165; ++i) EXPECT_EQ(p[i], (i - 468) % 17 == 16 ? 0x00 : 0x02) << i;
}

TEST(Gprmc, FormatAndChecksum) {
  const std::string s = make_gprmc(example_tst());
  EXPECT_EQ(s.rfind("$GPRMC,093015.00,A,", 0), 0u) << s;
  EXPECT_NE(s.find(",120526,"), std::string::npos) << s;
  ASSERT_GE(s.size(), 4u);
  EXPECT_EQ(s[s.size() - 3], '*');
  unsigned x = 0;
  for (std::size_t i = 1; i < s.size() - 3; ++i) x ^= static_cast<unsigned char>(s[i]);
  EXPECT_EQ(std::stoul(s.substr(s.size() - 2), nullptr, 16), x);
  EXPECT_LE(s.size(), 86u);
  // The real GPRMC from the RS-16's DIFOP carries checksum 7f.
  EXPECT_EQ(nmea_checksum("$GPRMC,124005.00,A,2235.02713,N,11357.65398,E,0.064,,011218,,,D*7f"), 0x7F);
}

}  // namespace
}  // namespace armap::sim
