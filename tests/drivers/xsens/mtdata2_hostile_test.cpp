// Hostile input for the MTData2 parser: truncation, sizes that do not fit the data type, zero
// sizes, bad format bits, random bytes. Never a crash; always a reason that names the packet.
#include <gtest/gtest.h>

#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include "armap/xsens/mtdata2_parser.hpp"

namespace armap::xsens {
namespace {

void put_packet(std::vector<std::uint8_t>& out, std::uint16_t id, std::vector<std::uint8_t> data) {
  out.push_back(static_cast<std::uint8_t>(id >> 8));
  out.push_back(static_cast<std::uint8_t>(id));
  out.push_back(static_cast<std::uint8_t>(data.size()));
  out.insert(out.end(), data.begin(), data.end());
}

// PacketCounter 0x1234, the rig's first output.
std::vector<std::uint8_t> counter_packet() {
  std::vector<std::uint8_t> p;
  put_packet(p, 0x1020, {0x12, 0x34});
  return p;
}

TEST(Mtdata2Hostile, EmptyPayloadIsZeroPackets) {
  Mtdata2Values v;
  const auto r = parse_mtdata2({}, v);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.packets, 0);
  EXPECT_EQ(v.present, 0u);
}

TEST(Mtdata2Hostile, TruncatedHeaderKeepsWhatCameBefore) {
  auto p = counter_packet();
  p.push_back(0x40);
  p.push_back(0x20);  // a data id without its size byte
  Mtdata2Values v;
  const auto r = parse_mtdata2(p, v);
  EXPECT_EQ(r.status, Mtdata2Status::kTruncatedHeader);
  EXPECT_EQ(r.offset, 5);
  EXPECT_EQ(r.data_id, 0x4020);
  EXPECT_TRUE(v.has(Field::kPacketCounter));
  EXPECT_EQ(v.packet_counter, 0x1234);
  EXPECT_NE(describe(r).find("truncated packet header"), std::string::npos) << describe(r);
}

TEST(Mtdata2Hostile, TruncatedDataStopsAndSaysHowMuchWasClaimed) {
  auto p = counter_packet();
  put_packet(p, 0x4020, std::vector<std::uint8_t>(12, 0));
  p.resize(p.size() - 4);  // cut the acceleration short
  Mtdata2Values v;
  const auto r = parse_mtdata2(p, v);
  EXPECT_EQ(r.status, Mtdata2Status::kTruncatedData);
  EXPECT_EQ(r.data_id, 0x4020);
  EXPECT_EQ(r.size, 12);
  EXPECT_FALSE(v.has(Field::kAcceleration));
  EXPECT_TRUE(v.has(Field::kPacketCounter));
  EXPECT_NE(describe(r).find("0x4020 (Acceleration)"), std::string::npos) << describe(r);
}

TEST(Mtdata2Hostile, SizeMismatchSkipsThatPacketOnlyAndNamesTheFormat) {
  std::vector<std::uint8_t> p;
  put_packet(p, 0x4020, std::vector<std::uint8_t>(10, 0));  // float32 acceleration needs 12
  put_packet(p, 0x1020, {0x00, 0x07});
  put_packet(p, 0x8022, std::vector<std::uint8_t>(12, 0));  // fixed16.32 rate of turn needs 18
  Mtdata2Values v;
  const auto r = parse_mtdata2(p, v);
  EXPECT_EQ(r.status, Mtdata2Status::kSizeMismatch);
  EXPECT_EQ(r.data_id, 0x4020);  // the first problem
  EXPECT_EQ(r.expected_size, 12);
  EXPECT_EQ(r.bad_packets, 2);
  EXPECT_EQ(r.packets, 1);
  EXPECT_EQ(v.packet_counter, 7);
  EXPECT_FALSE(v.has(Field::kAcceleration));
  EXPECT_EQ(describe(r),
            "size mismatch: data id 0x4020 (Acceleration, float32) at payload offset 0 has 10 bytes, needs 12");
}

TEST(Mtdata2Hostile, ZeroSizeKnownTypeIsAMismatchZeroSizeUnknownIsSkipped) {
  std::vector<std::uint8_t> p;
  put_packet(p, 0x2010, {});  // Quaternion with no data
  put_packet(p, 0x0F00, {});  // an id nobody defines
  put_packet(p, 0xE020, {0, 0, 0, 3});
  Mtdata2Values v;
  const auto r = parse_mtdata2(p, v);
  EXPECT_EQ(r.status, Mtdata2Status::kSizeMismatch);
  EXPECT_EQ(r.data_id, 0x2010);
  EXPECT_EQ(r.size, 0);
  EXPECT_EQ(r.unknown_packets, 1);
  EXPECT_EQ(v.status_word, 3u);
}

TEST(Mtdata2Hostile, UnknownIdsAreSkippedAndCountedNotErrors) {
  std::vector<std::uint8_t> p;
  put_packet(p, 0xA010, std::vector<std::uint8_t>(20, 0xAA));  // RawAccGyrMagTemp: not decoded
  put_packet(p, 0x1020, {0xFF, 0xFF});
  Mtdata2Values v;
  const auto r = parse_mtdata2(p, v);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.unknown_packets, 1);
  EXPECT_EQ(v.packet_counter, 0xFFFF);
  Mtdata2Counters c;
  c.add(r);
  c.add(r);
  EXPECT_EQ(c.unknown_packets, 2u);
  EXPECT_EQ(c.clean_messages, 0u);
}

TEST(Mtdata2Hostile, IntegerTypesRefuseFormatBits) {
  std::vector<std::uint8_t> p;
  put_packet(p, 0x1062, {0, 0, 0, 1});  // SampleTimeFine "in fixed16.32"
  Mtdata2Values v;
  const auto r = parse_mtdata2(p, v);
  EXPECT_EQ(r.status, Mtdata2Status::kBadFormatBits);
  EXPECT_FALSE(v.has(Field::kSampleTimeFine));
}

TEST(Mtdata2Hostile, SatInfoSizeMustMatchItsSatelliteCount) {
  std::vector<std::uint8_t> p;
  put_packet(p, 0x7020, {0, 0, 0, 1, /*num_svs*/ 2, 0, 0, 0, 1, 2, 3, 4});  // one entry, says two
  Mtdata2Values v;
  const auto r = parse_mtdata2(p, v);
  EXPECT_EQ(r.status, Mtdata2Status::kSizeMismatch);
  EXPECT_NE(describe(r).find("8 + 4 x num_svs"), std::string::npos);
}

// Values worked out by hand from the format definitions (sensors.md §2.4), not from our encoder.
TEST(Mtdata2Formats, FixedPointAndFloatEncodings) {
  std::vector<std::uint8_t> p;
  put_packet(p, 0x0811, {0x00, 0x18, 0x00, 0x00});                                // 12.20: 1.5
  put_packet(p, 0x5022, {0xC0, 0x00, 0x00, 0x00, 0xFF, 0xFE});                    // 16.32: -1.25 as [b3 b2 b1 b0 b5 b4]
  put_packet(p, 0x2033, {0x40, 0x09, 0x21, 0xFB, 0x54, 0x44, 0x2D, 0x18,          // pi
                         0xBF, 0xF0, 0,    0,    0,    0,    0,    0,             // -1
                         0,    0,    0,    0,    0,    0,    0,    1});           // smallest subnormal
  put_packet(p, 0x4020, {0x41, 0x1C, 0xF5, 0xC3, 0, 0, 0, 0, 0xBF, 0x80, 0, 0});  // 9.81f, 0, -1
  Mtdata2Values v;
  const auto r = parse_mtdata2(p, v);
  ASSERT_TRUE(r.ok()) << describe(r);
  EXPECT_EQ(v.temperature_c.value[0], 1.5);
  EXPECT_EQ(v.temperature_c.format, NumberFormat::kFixed1220);
  EXPECT_EQ(v.altitude_ellipsoid_m.value[0], -1.25);
  EXPECT_EQ(v.euler_angles_deg.value[0], std::numbers::pi);
  EXPECT_EQ(v.euler_angles_deg.value[1], -1.0);
  EXPECT_EQ(v.euler_angles_deg.value[2], 4.9406564584124654e-324);
  EXPECT_EQ(v.acceleration_m_s2.value[0], static_cast<double>(9.81f));
  EXPECT_EQ(v.acceleration_m_s2.value[2], -1.0);
}

TEST(Mtdata2Formats, CoordinateFrameBitsAreKept) {
  std::vector<std::uint8_t> p;
  put_packet(p, 0x2014, std::vector<std::uint8_t>(16, 0));  // quaternion, NED
  put_packet(p, 0x2038, std::vector<std::uint8_t>(12, 0));  // euler, NWU
  Mtdata2Values v;
  ASSERT_TRUE(parse_mtdata2(p, v).ok());
  EXPECT_EQ(v.quaternion.frame, CoordinateFrame::kNed);
  EXPECT_EQ(v.euler_angles_deg.frame, CoordinateFrame::kNwu);
}

TEST(Mtdata2Hostile, RandomBytesNeverCrashAndTheResultIsConsistent) {
  std::mt19937 rng(20240611);
  Mtdata2Values v;
  std::vector<std::uint8_t> p;
  std::size_t problems = 0;
  for (int trial = 0; trial < 200000; ++trial) {
    p.resize(rng() % 300);
    for (auto& b : p) b = static_cast<std::uint8_t>(rng());
    const auto r = parse_mtdata2(p, v);
    if (!r.ok()) {
      ++problems;
      EXPECT_LT(r.offset, std::max<std::size_t>(p.size(), 1)) << trial;
      EXPECT_FALSE(describe(r).empty());
    }
    EXPECT_LE(std::size_t{r.packets} + r.unknown_packets + r.bad_packets, p.size() / 3 + 1);
  }
  EXPECT_GT(problems, 0u);  // random bytes are nearly always wrong somewhere
}

}  // namespace
}  // namespace armap::xsens
