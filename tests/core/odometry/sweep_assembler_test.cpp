#include "armap/odometry/sweep_assembler.hpp"

#include <gtest/gtest.h>

namespace armap::odometry {
namespace {

// A rotation of `lidar` starting at start_us: points spread over 100 ms.
Scan rotation(std::uint8_t lidar, TstUs start_us) {
  Scan s;
  s.lidar_id = lidar;
  s.stamp_tst_us = start_us;
  s.complete = true;
  for (int i = 0; i < 100; ++i) {
    LidarPoint p;
    p.x = 1;
    p.dt_ns = i * 1'000'000;
    p.lidar_id = lidar;
    s.points.push_back(p);
  }
  return s;
}

TEST(SweepAssembler, AttachesTheOtherLidarsNearestRotation) {
  SweepAssembler a(2);
  Sweep sweep;
  // Lidar 1 runs 37 ms behind lidar 0; arrival order is by completion time.
  for (int k = 0; k < 10; ++k) {
    a.add(rotation(0, k * 100'000));
    while (a.pop(sweep)) {
      ASSERT_EQ(sweep.scans.size(), 2u) << k;
      EXPECT_EQ(sweep.scans[0].lidar_id, 0);
      EXPECT_EQ(sweep.scans[1].stamp_tst_us - sweep.scans[0].stamp_tst_us, 37'000);
      EXPECT_EQ(sweep.reference_tst_us, sweep.scans[0].stamp_tst_us + 49'500);
      EXPECT_EQ(sweep.begin_tst_us, sweep.scans[0].stamp_tst_us);
    }
    a.add(rotation(1, k * 100'000 + 37'000));
  }
  EXPECT_GE(a.counters().sweeps, 8u);
  EXPECT_EQ(a.counters().unmatched_scans, 0u);
}

TEST(SweepAssembler, ALidarThatDropsOutDoesNotStallTheSweeps) {
  SweepAssembler a(2);
  Sweep sweep;
  int sweeps = 0, single = 0;
  for (int k = 0; k < 20; ++k) {
    a.add(rotation(0, k * 100'000));
    if (k < 5 || k >= 15) a.add(rotation(1, k * 100'000 + 60'000));
    while (a.pop(sweep)) {
      ++sweeps;
      single += sweep.scans.size() == 1;
    }
  }
  int led_by_other = 0;
  while (a.pop(sweep, true)) {
    ++sweeps;
    led_by_other += sweep.scans.front().lidar_id != 0;
  }
  // Every primary rotation is released; at the end, lidar 1's last rotation (nearest to a primary
  // rotation that never came) is flushed on its own.
  EXPECT_EQ(sweeps - led_by_other, 20);
  EXPECT_LE(led_by_other, 1);
  EXPECT_GE(single, 9);  // the ten rotations without lidar 1 (edges may pair either way)
}

TEST(SweepAssembler, TheOtherLidarLeadsWhileThePrimaryIsSilent) {
  SweepAssembler a(2);
  Sweep sweep;
  int sweeps = 0;
  for (int k = 0; k < 10; ++k) {
    a.add(rotation(1, k * 100'000));
    while (a.pop(sweep)) {
      ++sweeps;
      EXPECT_EQ(sweep.scans.front().lidar_id, 1);
    }
  }
  EXPECT_GE(sweeps, 5);
}

TEST(SweepAssembler, EmptyAndUnknownRotationsAreCountedNotUsed) {
  SweepAssembler a(2);
  Scan empty = rotation(0, 0);
  empty.points.clear();
  a.add(empty);
  a.add(rotation(7, 0));
  Sweep sweep;
  EXPECT_FALSE(a.pop(sweep, true));
  EXPECT_EQ(a.counters().empty_scans, 1u);
  EXPECT_EQ(a.counters().unmatched_scans, 1u);
}

}  // namespace
}  // namespace armap::odometry
