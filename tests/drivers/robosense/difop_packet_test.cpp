// DIFOP decoding: fields of the real unit's layout and every rejection path.
#include "armap/robosense/difop_packet.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "rs16_test_packets.hpp"

namespace armap::robosense {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(DifopPacket, Fields) {
  DifopInfo d;
  ASSERT_TRUE(parse_difop(test::make_difop(0x01, 0x07, test::kRealPitch, {2026, 5, 12, 9, 30, 0, 100, 0}), d).ok());
  EXPECT_EQ(d.rpm, 600);
  EXPECT_EQ(d.lidar_ip, (std::array<std::uint8_t, 4>{192, 168, 1, 200}));
  EXPECT_EQ(d.host_ip, (std::array<std::uint8_t, 4>{192, 168, 1, 102}));
  EXPECT_EQ(d.mac[0], 0x40);
  EXPECT_EQ(d.msop_port, 6699);
  EXPECT_EQ(d.msop_dest_port, 6699);
  EXPECT_EQ(d.difop_port, 7788);
  EXPECT_EQ(d.difop_dest_port, 7788);
  EXPECT_EQ(d.fov_start_cdeg, 0);
  EXPECT_EQ(d.fov_end_cdeg, 36000);
  EXPECT_EQ(d.return_mode, config::ReturnMode::kStrongest);
  EXPECT_TRUE(d.time_valid);
  EXPECT_EQ(d.time_tst_us, 1778578200LL * 1'000'000 + 100'000);
  EXPECT_TRUE(d.pps_valid());
  EXPECT_TRUE(d.gprmc_valid());
  EXPECT_TRUE(d.time_synced());
  EXPECT_NEAR(d.realtime_rpm, 599.667, 1e-3);
  EXPECT_EQ(d.gprmc, "$GPRMC,093000.00,A,4807.038,N,01131.000,E,0.0,0.0,120526,,,A*6A");
  EXPECT_EQ(d.angles_problem, AnglesProblem::kNone);
  EXPECT_NEAR(d.vertical_angles_rad[0], -15.0094 * kDeg, 1e-12);
  EXPECT_NEAR(d.vertical_angles_rad[7], -1.0026 * kDeg, 1e-12);
  EXPECT_NEAR(d.vertical_angles_rad[8], 14.9994 * kDeg, 1e-12);
  EXPECT_NEAR(d.vertical_angles_rad[15], 1.0026 * kDeg, 1e-12);
  EXPECT_DOUBLE_EQ(d.distance_lsb_m, 0.005);  // top FW 06 30 00 54 00
}

TEST(DifopPacket, ReturnModes) {
  DifopInfo d;
  ASSERT_TRUE(parse_difop(test::make_difop(0x00), d).ok());
  EXPECT_EQ(d.return_mode, config::ReturnMode::kDual);
  ASSERT_TRUE(parse_difop(test::make_difop(0x02), d).ok());
  EXPECT_EQ(d.return_mode, config::ReturnMode::kLast);
  const DifopCheck helios = parse_difop(test::make_difop(0x04), d);  // Helios "strongest"
  EXPECT_EQ(helios.status, DifopStatus::kUnknownReturnMode);
  EXPECT_EQ(helios.detail, 4);
  EXPECT_NE(describe(helios).find("not an RS-16 DIFOP"), std::string::npos);
}

TEST(DifopPacket, OldFirmwareHasCentimetreLsb) {
  // ros_rslidar rawdata.cc processDifop: top-board FW bytes 41..43 (sensors.md §1.2).
  const std::uint8_t old[4][3] = {{0, 0, 0}, {0xFF, 0xFF, 0xFF}, {0x55, 0xAA, 0x5A}, {0xE9, 0x01, 0x00}};
  for (const auto& o : old) {
    auto b = test::make_difop();
    b[41] = o[0];
    b[42] = o[1];
    b[43] = o[2];
    DifopInfo d;
    ASSERT_TRUE(parse_difop(b, d).ok());
    EXPECT_DOUBLE_EQ(d.distance_lsb_m, 0.01);
  }
}

TEST(DifopPacket, AnglesProblems) {
  DifopInfo d;
  std::array<std::uint32_t, 16> zeros{};
  ASSERT_TRUE(parse_difop(test::make_difop(1, 7, zeros), d).ok());
  EXPECT_EQ(d.angles_problem, AnglesProblem::kUnflashed);
  std::array<std::uint32_t, 16> ff;
  ff.fill(0xFFFFFF);
  ASSERT_TRUE(parse_difop(test::make_difop(1, 7, ff), d).ok());
  EXPECT_EQ(d.angles_problem, AnglesProblem::kUnflashed);
  auto wild = test::kRealPitch;
  wild[12] = 250001;  // 25.0001 deg
  ASSERT_TRUE(parse_difop(test::make_difop(1, 7, wild), d).ok());
  EXPECT_EQ(d.angles_problem, AnglesProblem::kOutOfRange);
}

TEST(DifopPacket, BadTimeIsReportedNotFatal) {
  auto b = test::make_difop(1, 7, test::kRealPitch, {2026, 13, 1});
  DifopInfo d;
  ASSERT_TRUE(parse_difop(b, d).ok());
  EXPECT_FALSE(d.time_valid);
}

TEST(DifopPacket, Rejections) {
  DifopInfo d;
  auto b = test::make_difop();
  std::vector<std::uint8_t> short_b(b.begin(), b.end() - 1);
  EXPECT_EQ(parse_difop(short_b, d).status, DifopStatus::kWrongLength);
  EXPECT_EQ(parse_difop(short_b, d).detail, 1247);
  EXPECT_EQ(parse_difop(std::span<const std::uint8_t>{}, d).status, DifopStatus::kWrongLength);
  auto msop = test::make_msop(0, 40, 100, 1);
  EXPECT_EQ(parse_difop(msop, d).status, DifopStatus::kMsopOnDifopPort);
  for (std::size_t i = 0; i < 8; ++i) {
    auto c = b;
    c[i] ^= 0x80;
    EXPECT_EQ(parse_difop(c, d).status, DifopStatus::kWrongMagic) << i;
  }
  auto tail = b;
  tail[1247] = 0xF1;
  EXPECT_EQ(parse_difop(tail, d).status, DifopStatus::kBadTail);
  for (int s = 0; s < kDifopStatusCount; ++s) {
    EXPECT_STRNE(to_string(static_cast<DifopStatus>(s)), "unknown");
    EXPECT_NE(describe(DifopCheck{static_cast<DifopStatus>(s), 1}), "unknown DIFOP status");
  }
}

}  // namespace
}  // namespace armap::robosense
