// Rs16Stream: waiting for DIFOP, the flagged nominal-angle fallback, clock state, loss from the
// packet counter, DIFOP-driven return mode, and rejection counters.
#include "armap/robosense/rs16_stream.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "rs16_test_packets.hpp"

namespace armap::robosense {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

config::LidarConfig lidar() {
  config::LidarConfig l;
  l.id = "lidar_h";
  l.model = "RS-16";
  const double nominal[16] = {-15, -13, -11, -9, -7, -5, -3, -1, 15, 13, 11, 9, 7, 5, 3, 1};
  for (std::size_t i = 0; i < 16; ++i) l.nominal_vertical_angles_rad[i] = nominal[i] * kDeg;
  return l;
}

std::vector<std::uint8_t> msop(std::uint32_t seq, int year = 2026, unsigned az = 0, int ms = 0) {
  return test::make_msop(az, 40, 2000, seq, {year, 5, 12, 9, 30, 0, ms, 0});
}

TEST(Rs16Stream, WaitsForDifop) {
  Rs16Stream s(lidar(), 0);
  const MsopCheck c = s.on_msop(msop(1));
  EXPECT_EQ(c.status, MsopStatus::kWaitingForDifop);
  EXPECT_EQ(s.counters().msop_rejected[static_cast<std::size_t>(MsopStatus::kWaitingForDifop)], 1u);
  EXPECT_EQ(s.angle_source(), AngleSource::kNone);
  ASSERT_TRUE(s.on_difop(test::make_difop()).ok());
  EXPECT_EQ(s.angle_source(), AngleSource::kDifop);
  EXPECT_NEAR(s.calibration().vertical_rad[0], -15.0094 * kDeg, 1e-12);
  EXPECT_TRUE(s.on_msop(msop(2)).ok());
  EXPECT_EQ(s.counters().msop_accepted, 1u);
  EXPECT_EQ(s.counters().lost_packets, 0u);  // packets refused while waiting are not "lost"
  EXPECT_FALSE(s.using_nominal_angles());
}

TEST(Rs16Stream, NominalAnglesOnlyWhenAllowedAndFlagged) {
  Rs16StreamOptions opt;
  opt.allow_nominal_angles = true;
  Rs16Stream s(lidar(), 0, opt);
  ASSERT_TRUE(s.on_msop(msop(1)).ok());
  EXPECT_TRUE(s.using_nominal_angles());
  EXPECT_EQ(s.angle_source(), AngleSource::kNominal);
  EXPECT_EQ(s.counters().nominal_angle_packets, 1u);
  EXPECT_DOUBLE_EQ(s.calibration().vertical_rad[0], -15 * kDeg);
  ASSERT_TRUE(s.on_difop(test::make_difop()).ok());  // the unit's own angles replace them
  EXPECT_FALSE(s.using_nominal_angles());
  ASSERT_TRUE(s.on_msop(msop(2)).ok());
  EXPECT_EQ(s.counters().nominal_angle_packets, 1u);
  s.finish();
  Scan scan;
  ScanInfo info;
  ASSERT_TRUE(s.take_scan(scan, &info));
  EXPECT_EQ(info.nominal_angle_packets, 1u);  // the scan says it is mixed
}

TEST(Rs16Stream, UnflashedDifopAnglesKeepWaitingUnlessNominalAllowed) {
  std::array<std::uint32_t, 16> zeros{};
  Rs16Stream strict(lidar(), 0);
  ASSERT_TRUE(strict.on_difop(test::make_difop(1, 7, zeros)).ok());
  EXPECT_EQ(strict.on_msop(msop(1)).status, MsopStatus::kWaitingForDifop);
  Rs16StreamOptions opt;
  opt.allow_nominal_angles = true;
  Rs16Stream lax(lidar(), 0, opt);
  ASSERT_TRUE(lax.on_difop(test::make_difop(1, 7, zeros)).ok());
  EXPECT_TRUE(lax.using_nominal_angles());
  EXPECT_TRUE(lax.on_msop(msop(1)).ok());
}

TEST(Rs16Stream, ClockStates) {
  {
    Rs16Stream s(lidar(), 0);
    EXPECT_EQ(s.clock_status().state, LidarClockState::kUnknown);
    ASSERT_TRUE(s.on_difop(test::make_difop(1, 0x07)).ok());
    ASSERT_TRUE(s.on_msop(msop(1)).ok());
    EXPECT_EQ(s.clock_status().state, LidarClockState::kSynced);
  }
  {
    Rs16Stream s(lidar(), 0);
    ASSERT_TRUE(s.on_difop(test::make_difop(1, 0x03)).ok());  // PPS + GPRMC but not (yet) synced
    ASSERT_TRUE(s.on_msop(msop(1)).ok());
    EXPECT_EQ(s.clock_status().state, LidarClockState::kNotSynced);
    EXPECT_NE(describe(s.clock_status()).find("time not synced"), std::string::npos);
  }
  {
    // DIFOP bits claim sync but the header says 2017: the free-running clock wins.
    Rs16Stream s(lidar(), 0);
    ASSERT_TRUE(s.on_difop(test::make_difop(1, 0x07)).ok());
    ASSERT_TRUE(s.on_msop(msop(1, 2017)).ok());
    EXPECT_EQ(s.clock_status().state, LidarClockState::kNotSynced);
    EXPECT_FALSE(s.clock_status().year_plausible);
  }
  EXPECT_EQ(assess_lidar_clock(false, 0, 2250).state, LidarClockState::kNotSynced);
  EXPECT_EQ(assess_lidar_clock(false, 0, 2026).state, LidarClockState::kUnknown);
}

TEST(Rs16Stream, CounterGapsAreLossAndResetsAreBreaks) {
  Rs16Stream s(lidar(), 0);
  ASSERT_TRUE(s.on_difop(test::make_difop()).ok());
  ASSERT_TRUE(s.on_msop(msop(100, 2026, 0, 0)).ok());
  ASSERT_TRUE(s.on_msop(msop(101, 2026, 480, 2)).ok());   // packets 1.33 ms apart, rounded up to ms
  ASSERT_TRUE(s.on_msop(msop(105, 2026, 2400, 8)).ok());  // 102..104 lost
  // 105 waits in the reorder window for 102..104 (msop_reorder.hpp): no loss counted yet.
  EXPECT_EQ(s.counters().lost_packets, 0u);
  ASSERT_TRUE(s.on_msop(msop(7, 2026, 2880, 10)).ok());  // counter reset (reboot): 105 goes on, loss counted
  EXPECT_EQ(s.counters().sequence_resets, 1u);
  EXPECT_EQ(s.counters().lost_packets, 3u);
  Scan scan;
  ScanInfo info;
  ASSERT_TRUE(s.take_scan(scan, &info));
  EXPECT_TRUE(info.ended_by_break);
  EXPECT_EQ(scan.lost_packets, 3u);
  // The counter wraps at 2^32 without loss.
  SequenceTracker t;
  t.observe(0xFFFFFFFFu, 0, 1332);
  EXPECT_EQ(t.observe(0, 1332, 1332).lost, 0u);
}

TEST(Rs16Stream, CounterAbsentFallsBackToTime) {
  SequenceTracker t;
  t.observe(0, 0, 1332);
  t.observe(0, 1333, 1332);
  EXPECT_TRUE(t.counter_absent());
  EXPECT_EQ(t.observe(0, 1333 + 4 * 1333, 1332).lost, 3u);
  EXPECT_TRUE(t.observe(0, 0, 1332).reset);  // time went backwards
}

TEST(Rs16Stream, DifopReturnModeWinsAndIsFlagged) {
  Rs16Stream s(lidar(), 0);  // rig: strongest
  ASSERT_TRUE(s.on_difop(test::make_difop(0x00)).ok());
  EXPECT_EQ(s.return_mode(), config::ReturnMode::kDual);
  EXPECT_TRUE(s.return_mode_mismatch());
  EXPECT_EQ(s.decoder().theoretical_block_step_cdeg(), 20);
  ASSERT_TRUE(s.on_msop(test::make_msop(0, 20, 2000, 1)).ok());
  s.finish();
  Scan scan;
  ASSERT_TRUE(s.take_scan(scan));
  ASSERT_EQ(scan.points.size(), 384u);
  EXPECT_EQ(scan.points[16].return_index, 1);
  EXPECT_EQ(scan.points[32].dt_ns, 55500);
}

TEST(Rs16Stream, PortMismatchIsFlagged) {
  Rs16Stream s(lidar(), 0);  // rig 6699/7788 defaults
  ASSERT_TRUE(s.on_difop(test::make_difop()).ok());
  EXPECT_FALSE(s.port_mismatch());
  auto b = test::make_difop();
  test::put_be16(b, 24, 2244);
  ASSERT_TRUE(s.on_difop(b).ok());
  EXPECT_TRUE(s.port_mismatch());
}

TEST(Rs16Stream, RejectionsAreCountedByReason) {
  Rs16Stream s(lidar(), 0);
  ASSERT_TRUE(s.on_difop(test::make_difop()).ok());
  std::vector<std::uint8_t> velodyne(1206);
  EXPECT_EQ(s.on_msop(velodyne).status, MsopStatus::kVelodynePacket);
  EXPECT_EQ(s.on_msop(test::make_difop()).status, MsopStatus::kDifopOnMsopPort);
  EXPECT_EQ(s.on_difop(msop(1)).status, DifopStatus::kMsopOnDifopPort);
  EXPECT_EQ(s.counters().msop_rejected_total(), 2u);
  EXPECT_EQ(s.counters().difop_rejected_total(), 1u);
  EXPECT_EQ(s.counters().difop_rejected[static_cast<std::size_t>(DifopStatus::kMsopOnDifopPort)], 1u);
}

}  // namespace
}  // namespace armap::robosense
