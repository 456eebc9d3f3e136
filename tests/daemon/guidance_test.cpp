// The pad's guidance rules over health snapshots: each flag holds while its condition does, keeps
// its `since`, and names what is wrong.
#include <gtest/gtest.h>

#include "armap/daemon/guidance.hpp"
#include "armap/daemon/pose_history.hpp"

namespace armap::daemon {
namespace {

HealthSnapshot healthy(HostNs t) {
  HealthSnapshot s;
  s.host_ns = t;
  s.uptime_s = 10;
  LidarSnapshot l;
  l.id = "lidar_h";
  l.silent_s = 0.01;
  l.sync = LidarSyncState::kSynced;
  s.lidars = {l};
  s.imu_state = ImuLinkState::kMeasuring;
  s.imu_silent_s = 0.01;
  s.pps_silent_s = 0.4;
  s.recorder = RecorderState::kRecording;
  s.free_bytes = std::uint64_t{100} << 30;
  return s;
}

bool has(const std::vector<GuidanceItem>& g, GuidanceFlag f) {
  for (const GuidanceItem& i : g) {
    if (i.flag == f) return true;
  }
  return false;
}

TEST(Guidance, AllWellSaysNothing) {
  GuidanceTracker t;
  const HealthSnapshot s = healthy(1'000'000'000);
  EXPECT_TRUE(t.update(s, nullptr, 1024).empty());
}

TEST(Guidance, EachConditionRaisesItsFlagWithAReason) {
  GuidanceTracker t;
  HealthSnapshot prev = healthy(1'000'000'000);
  HealthSnapshot s = healthy(1'200'000'000);
  s.lidars[0].silent_s = 3.2;
  s.imu_state = ImuLinkState::kConfiguring;
  s.imu_configure_failures = 2;
  s.degenerate_now = true;
  s.walking_too_fast = true;
  s.tilted_missing = true;
  s.disk_slow = true;
  s.total_drops = 5;
  s.free_bytes = std::uint64_t{1500} << 20;
  s.pps_silent_s = 3.0;
  const std::vector<GuidanceItem> g = t.update(s, &prev, 1024);
  for (GuidanceFlag f : {GuidanceFlag::kLidarSilent, GuidanceFlag::kImuGone, GuidanceFlag::kDegenerateStretch,
                         GuidanceFlag::kWalkingTooFast, GuidanceFlag::kNotCoveredByTilted, GuidanceFlag::kDiskTooSlow,
                         GuidanceFlag::kDrops, GuidanceFlag::kDiskLow, GuidanceFlag::kTimeServerSilent}) {
    EXPECT_TRUE(has(g, f)) << to_string(f);
  }
  for (const GuidanceItem& i : g) {
    EXPECT_FALSE(i.reason.empty()) << to_string(i.flag);
    EXPECT_EQ(i.since_host_ns, s.host_ns);
    if (i.flag == GuidanceFlag::kLidarSilent) {
      EXPECT_NE(i.reason.find("lidar_h: no packet for 3.2 s"), std::string::npos) << i.reason;
    }
    if (i.flag == GuidanceFlag::kImuGone) {
      EXPECT_NE(i.reason.find("2 attempts failed"), std::string::npos) << i.reason;
    }
  }
}

TEST(Guidance, SinceIsKeptWhileTheFlagHoldsAndResetAfter) {
  GuidanceTracker t;
  HealthSnapshot a = healthy(1'000'000'000);
  a.degenerate_now = true;
  HealthSnapshot b = healthy(2'000'000'000);
  b.degenerate_now = true;
  HealthSnapshot c = healthy(3'000'000'000);
  HealthSnapshot d = healthy(4'000'000'000);
  d.degenerate_now = true;
  EXPECT_EQ(t.update(a, nullptr, 1024).at(0).since_host_ns, a.host_ns);
  EXPECT_EQ(t.update(b, &a, 1024).at(0).since_host_ns, a.host_ns);
  EXPECT_TRUE(t.update(c, &b, 1024).empty());
  EXPECT_EQ(t.update(d, &c, 1024).at(0).since_host_ns, d.host_ns);
}

TEST(Guidance, SilenceIsNewsOnlyAfterTheStartGrace) {
  GuidanceTracker t;
  HealthSnapshot s = healthy(1'000'000'000);
  s.uptime_s = 1;
  s.lidars[0].silent_s = -1;
  s.imu_state = ImuLinkState::kOpening;
  s.pps_silent_s = -1;
  EXPECT_TRUE(t.update(s, nullptr, 1024).empty());
  s.uptime_s = 5;
  const auto g = t.update(s, nullptr, 1024);
  EXPECT_TRUE(has(g, GuidanceFlag::kLidarSilent));
  EXPECT_TRUE(has(g, GuidanceFlag::kImuGone));
  EXPECT_TRUE(has(g, GuidanceFlag::kTimeServerSilent));
}

TEST(PoseHistory, InterpolatesBetweenSweepsAndWaitsForTheNext) {
  PoseHistory h;
  PoseItem a;
  a.tst_us = 1'000'000;
  a.position = {0, 0, 0};
  PoseItem b = a;
  b.tst_us = 1'100'000;
  b.position = {1, 0, 0};
  b.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()));
  h.add(a);
  EXPECT_FALSE(h.at(1'050'000).has_value());  // no pose after it yet
  h.add(b);
  const auto p = h.at(1'025'000);
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->translation().x(), 0.25, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(p->rotation()).angle(), 0.05, 1e-9);
  EXPECT_FALSE(h.at(999'999).has_value());  // before the history
}

}  // namespace
}  // namespace armap::daemon

namespace armap::daemon {
namespace {

TEST(HealthSnapshot, RatesAreCountsOverTheTimeBetweenSnapshots) {
  config::RigConfig rig;
  rig.lidars.resize(2);
  rig.lidars[0].id = "a";
  rig.lidars[1].id = "b";
  DaemonHealth h;
  const HostNs t0 = 1'000'000'000'000;
  bump(h.receive.lidars[0].datagrams, 100);
  bump(h.imu.samples, 10);
  bump(h.time_server.pulses, 10);
  h.receive.lidars[0].last_host_ns.store(static_cast<std::uint64_t>(t0 + 5'000'000));  // after "now": age 0
  const HealthSnapshot a = take_snapshot(h, rig, t0, t0, nullptr);
  EXPECT_EQ(a.lidars[0].silent_s, 0.0);
  EXPECT_EQ(a.lidars[1].silent_s, -1.0);  // never heard
  bump(h.receive.lidars[0].datagrams, 750);
  bump(h.imu.samples, 100);
  bump(h.time_server.pulses, 100);
  const HealthSnapshot b = take_snapshot(h, rig, t0 + 1'000'000'000, t0, &a);
  EXPECT_DOUBLE_EQ(b.lidars[0].packets_per_s, 750.0);
  EXPECT_DOUBLE_EQ(b.imu_samples_per_s, 100.0);
  EXPECT_DOUBLE_EQ(b.pulses_per_s, 100.0);
}

// The flag's reason, or "(not raised)".
std::string reason_of(const std::vector<GuidanceItem>& g, GuidanceFlag f) {
  for (const GuidanceItem& i : g) {
    if (i.flag == f) return i.reason;
  }
  return "(not raised)";
}

// Counters that grow on a fault raise their flag at once and hold it kRecentS after they last grew.
TEST(Guidance, FaultCountersHoldTheirFlagForTheRecentWindow) {
  GuidanceTracker t;
  const HostNs s0 = 1'000'000'000;
  constexpr HostNs kTick = 200'000'000;  // the DDS loop's states, 5 a second
  HealthSnapshot s = healthy(s0);
  EXPECT_TRUE(t.update(s, nullptr, 1024).empty());
  for (int k = 1; k <= 5; ++k) {  // a second of losses and duplicates on lidar_h
    s = healthy(s0 + k * kTick);
    s.lidars[0].lost_packets = 10U * static_cast<unsigned>(k);
    s.lidars[0].duplicate_packets = 1;
    const std::vector<GuidanceItem> g = t.update(s, nullptr, 1024);
    const std::string reason = reason_of(g, GuidanceFlag::kLidarPackets);
    EXPECT_NE(reason.find("lidar lidar_h: "), std::string::npos) << reason;
    EXPECT_NE(reason.find(" lost, 1 duplicated datagrams in the last 2 s"), std::string::npos) << reason;
    for (const GuidanceItem& i : g) {
      if (i.flag == GuidanceFlag::kLidarPackets) {
        EXPECT_EQ(i.since_host_ns, s0 + kTick);
      }
    }
  }
  // The counters stop growing at 1.0 s: the flag holds until 2 s later, then clears.
  HealthSnapshot last = s;
  for (int k = 6; k <= 20; ++k) {
    last.host_ns = s0 + k * kTick;
    const bool held = has(t.update(last, nullptr, 1024), GuidanceFlag::kLidarPackets);
    EXPECT_EQ(held, k * kTick < 5 * kTick + 2'000'000'000) << k;
  }
}

TEST(Guidance, ForeignSendersLineNoiseAndLostTimeFramesAreNamed) {
  GuidanceTracker t;
  HealthSnapshot s = healthy(1'000'000'000);
  t.update(s, nullptr, 1024);
  s.host_ns += 300'000'000;
  s.unknown_sender = 1;
  s.unknown_sender_ip = "10.0.0.9";
  s.imu_garbage_bytes = 64;
  s.imu_bad_checksums = 1;
  s.lost_pulses = 10;
  s.lost_pps = 1;
  const std::vector<GuidanceItem> g = t.update(s, nullptr, 1024);
  EXPECT_NE(reason_of(g, GuidanceFlag::kLidarPackets).find("1 datagram on the lidar ports from 10.0.0.9"), std::string::npos);
  EXPECT_NE(reason_of(g, GuidanceFlag::kImuLineErrors).find("64 garbage bytes, 1 message with a bad checksum"),
            std::string::npos)
      << reason_of(g, GuidanceFlag::kImuLineErrors);
  EXPECT_NE(reason_of(g, GuidanceFlag::kTimeFramesLost).find("1 PPS, 10 IMU pulse frames lost"), std::string::npos)
      << reason_of(g, GuidanceFlag::kTimeFramesLost);
}

TEST(Guidance, ARebootAnOverduePpsAndAFailedCapture) {
  GuidanceTracker t;
  HealthSnapshot s = healthy(1'000'000'000);
  t.update(s, nullptr, 1024);
  s.host_ns += 300'000'000;
  s.imu_wake_ups = 1;
  s.pps_silent_s = 1.7;
  s.capture_failure = "capture 3: lens 2: no image";
  s.capture_failure_age_s = 0.2;
  std::vector<GuidanceItem> g = t.update(s, nullptr, 1024);
  EXPECT_NE(reason_of(g, GuidanceFlag::kImuLineErrors).find("IMU rebooted"), std::string::npos);
  EXPECT_NE(reason_of(g, GuidanceFlag::kTimeFramesLost).find("no PPS frame for 1.7 s"), std::string::npos);
  EXPECT_FALSE(has(g, GuidanceFlag::kTimeServerSilent));  // not yet: 2.5 s
  EXPECT_NE(reason_of(g, GuidanceFlag::kCaptureFailed).find("capture 3: lens 2: no image"), std::string::npos);
  s.capture_failure_age_s = kCaptureFailureShownS + 0.1;
  s.pps_silent_s = 0.3;
  s.host_ns += 2'500'000'000;
  g = t.update(s, nullptr, 1024);
  EXPECT_TRUE(g.empty()) << g.size();
}

}  // namespace
}  // namespace armap::daemon
