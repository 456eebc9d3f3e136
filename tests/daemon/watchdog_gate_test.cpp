// WatchdogGate: the keep-alive is allowed only when every stage beat since the last check, and
// the gate names the ones that did not.
#include "armap/daemon/watchdog_gate.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>

namespace armap::daemon {
namespace {

TEST(WatchdogGate, PassesOnlyWhenEveryStageAdvancedSinceTheLastCheck) {
  std::atomic<std::uint64_t> lidar{0};
  std::atomic<std::uint64_t> imu{0};
  WatchdogGate gate;
  gate.watch("lidar_rx", lidar);
  gate.watch("imu_rx", imu);
  EXPECT_EQ(gate.stage_count(), 2U);

  EXPECT_FALSE(gate.all_progressed());  // nobody beat since registration
  EXPECT_EQ(gate.stalled_names(), "lidar_rx, imu_rx");

  lidar.fetch_add(1);
  imu.fetch_add(3);
  EXPECT_TRUE(gate.all_progressed());
  EXPECT_TRUE(gate.stalled().empty());
  EXPECT_EQ(gate.stalled_names(), "");

  lidar.fetch_add(1);  // imu stuck
  EXPECT_FALSE(gate.all_progressed());
  ASSERT_EQ(gate.stalled().size(), 1U);
  EXPECT_EQ(gate.stalled()[0], "imu_rx");

  // The beats between the two checks count once: a stage must beat again for the next one.
  imu.fetch_add(1);
  EXPECT_FALSE(gate.all_progressed());
  EXPECT_EQ(gate.stalled_names(), "lidar_rx");
}

TEST(WatchdogGate, CountsFromTheValueAtRegistration) {
  std::atomic<std::uint64_t> decode{41};
  WatchdogGate gate;
  gate.watch("decode", decode);
  EXPECT_FALSE(gate.all_progressed());  // 41 is old progress
  decode.fetch_add(1);
  EXPECT_TRUE(gate.all_progressed());
}

TEST(WatchdogGate, WithNoStageItPasses) {
  WatchdogGate gate;
  EXPECT_TRUE(gate.all_progressed());
}

}  // namespace
}  // namespace armap::daemon
