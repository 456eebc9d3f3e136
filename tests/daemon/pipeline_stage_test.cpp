// PipelineStage, the daemon's decode + odometry thread, driven in-process from a simulated
// bundle's records in their host-time order (what the receive, IMU and time-server threads would
// push): it must give the poses the offline odometry gives over the same bundle (the online and
// offline clocks are one: SensorStamper), and no allocation per datagram once warmed up, except in
// the calls that hand a finished rotation to the odometry (per rotation, not per packet).
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <span>
#include <cstdio>
#include <cstring>
#include <vector>

#include "armap/bundle/bundle_reader.hpp"
#include "armap/bundle_input/bundle_sensor_reader.hpp"
#include "armap/bundle_input/sensor_stamper.hpp"
#include "armap/clock/live_pulse_pairing.hpp"
#include "armap/daemon/daemon_rings.hpp"
#include "armap/daemon/pipeline_stage.hpp"
#include "armap/net/udp_binding.hpp"
#include "armap/odometry/odometry_front_end.hpp"
#include "armap/test/counting_allocator.hpp"
#include "armap/test/scratch_dir.hpp"
#include "armap/test/sim_bundle.hpp"
#include "armap/timeserver/can_log_frames.hpp"
#include "armap/xsens/imu_sample_from_mtdata2.hpp"
#include "armap/xsens/message_ids.hpp"
#include "armap/xsens/mtdata2_parser.hpp"

namespace armap::daemon {
namespace {

struct Fixture {
  std::string dir;
  config::RigConfig rig;
};

const Fixture& office() {
  static const Fixture f = [] {
    static test::ScratchDir scratch("pipeline_stage");
    Fixture out;
    out.dir = test::simulate_office(scratch.path() + "/office", 5, 60.0);  // "a replayed minute"
    out.rig = bundle::BundleReader(out.dir).rig();
    return out;
  }();
  return f;
}

int binding_of(const std::vector<net::UdpBinding>& bindings, int lidar, std::uint16_t port) {
  for (std::size_t i = 0; i < bindings.size(); ++i) {
    if (bindings[i].lidar_index == lidar && bindings[i].port == port) return static_cast<int>(i);
  }
  return -1;
}

struct CoverageSample {
  TstUs tst_us = 0;
  bool missing = false, uncovered = false;
  std::uint64_t uncovered_permille = 0;
};

struct PipelineRun {
  std::vector<PoseItem> poses;
  std::vector<CoverageSample> coverage;  // the tilted lidar's, as the health said when each pose came
  std::uint64_t datagrams = 0;
  std::uint64_t datagram_calls_with_allocations = 0;  // calls that finished no rotation
  std::uint64_t rotation_calls = 0;
};

// Lets a test change a datagram's bytes before the pipeline sees them (lidar index, payload).
using DatagramEdit = std::function<void(int, std::span<std::uint8_t>)>;

// Datagrams received in [from_ns, to_ns) after the first record never reach the stage (the receive
// thread drops them when the pipeline's ring is full: a pipeline that fell behind).
struct DroppedSpan {
  HostNs from_ns = 0, to_ns = 0;
};

PipelineRun run_pipeline(const Fixture& f, DaemonHealth& health, DaemonRings& rings, const DatagramEdit& edit = {},
                         HostNs max_span_ns = 0, DroppedSpan dropped = {}) {
  const std::vector<net::UdpBinding> bindings = net::lidar_bindings(f.rig);
  PipelineStage stage(f.rig, bindings, rings, health);
  bundle::BundleReader reader(f.dir);
  bundle::BundleRecord r;
  PipelineRun run;
  const auto take_poses = [&] {
    while (PoseItem* p = rings.poses.front()) {
      run.poses.push_back(*p);
      const PipelineHealth& h = health.pipeline;
      run.coverage.push_back({p->tst_us, h.tilted_missing.load() != 0, h.tilted_uncovered.load() != 0,
                              h.tilted_uncovered_permille.load()});
      rings.poses.pop();
    }
    while (rings.previews.front()) rings.previews.pop();
  };
  std::uint64_t scans_before = 0;
  HostNs first_ns = 0;
  while (reader.next(r)) {
    if (first_ns == 0) first_ns = r.host_ns;
    if (max_span_ns > 0 && r.host_ns - first_ns > max_span_ns) break;
    bool is_datagram = false;
    if (r.kind == bundle::StreamKind::kLidar) {
      if (r.lidar.lidar_index < 0) continue;
      if (r.host_ns - first_ns >= dropped.from_ns && r.host_ns - first_ns < dropped.to_ns) continue;
      const int b = binding_of(bindings, r.lidar.lidar_index, r.lidar.udp.dst.port);
      if (b < 0) throw std::runtime_error("a datagram to no rig port");
      rings.lidar_to_pipeline.try_emplace_with([&](LidarDatagramItem& item) {
        item.host_ns = r.host_ns;
        item.src = r.lidar.udp.src;
        item.dst = r.lidar.udp.dst;
        item.binding = static_cast<std::uint16_t>(b);
        item.size = static_cast<std::uint16_t>(r.lidar.udp.payload.size());
        std::memcpy(item.bytes.data(), r.lidar.udp.payload.data(), item.size);
        if (edit) edit(r.lidar.lidar_index, std::span<std::uint8_t>(item.bytes.data(), item.size));
      });
      is_datagram = true;
      ++run.datagrams;
    } else if (r.kind == bundle::StreamKind::kCan) {
      timeserver::LoggedCanFrame logged;
      if (!timeserver::from_can_log_record(r.can, f.rig.time_server.ids, logged, nullptr)) continue;
      CanFrameItem item;
      item.host_ns = r.host_ns;
      item.frame = logged.frame;
      item.sent_by_host = logged.direction == timeserver::CanDirection::kHostToTs;
      rings.can_to_pipeline.try_push(item);
    } else {
      if (r.imu.message.mid != xsens::mid::kMtData2) continue;
      xsens::Mtdata2Values values;
      if (!xsens::parse_mtdata2(r.imu.message.payload, values).ok()) continue;
      ImuSampleItem item;
      if (!xsens::imu_sample_from_mtdata2(values, r.host_ns, item.sample).ok()) continue;
      // The IMU thread stamps the read; a message arrives ~6 ms after its pulse (serial).
      item.host_ns = r.host_ns + 6'000'000;
      rings.imu_to_pipeline.try_push(item);
    }
    const std::uint64_t allocations_before = test::thread_allocation_count();
    stage.drain_once();
    const std::uint64_t allocations = test::thread_allocation_count() - allocations_before;
    std::uint64_t scans = 0;
    for (const auto& s : health.pipeline.scans) scans += s.load();
    const bool finished_rotation = scans != scans_before;
    scans_before = scans;
    // Warm-up: the first seconds grow the decoders' and the assembler's buffers to size.
    if (is_datagram && run.datagrams > 3000) {
      if (finished_rotation) {
        ++run.rotation_calls;
      } else if (allocations > 0) {
        ++run.datagram_calls_with_allocations;
      }
    }
    take_poses();
  }
  take_poses();
  return run;
}

std::vector<odometry::OdometryResult> run_offline(const Fixture& f) {
  bundle_input::BundleSensorReader reader(f.dir);
  odometry::OdometryFrontEnd front_end(reader.rig());
  std::vector<odometry::OdometryResult> out;
  bundle_input::SensorEvent e;
  odometry::OdometryResult r;
  while (reader.next(e)) {
    if (e.kind == bundle_input::SensorEvent::Kind::kScan) front_end.add_scan(std::move(e.scan));
    if (e.kind == bundle_input::SensorEvent::Kind::kImu) front_end.add_imu(e.imu);
    while (front_end.poll(r)) out.push_back(r);
  }
  return out;
}

// The live pairing of IMU messages to pulses (LivePulsePairing, by arrival and PacketCounter)
// gives every sample the TST the recording's pairing (BundleReader, by counting from can.log's
// first pulse) gives it.
TEST(PipelineStage, LivePairingStampsLikeTheRecordingsPairing) {
  const Fixture& f = office();
  std::vector<TstUs> offline;
  {
    bundle_input::BundleSensorReader reader(f.dir);
    bundle_input::SensorEvent e;
    while (reader.next(e)) {
      if (e.kind == bundle_input::SensorEvent::Kind::kImu) offline.push_back(e.imu.tst_us);
    }
  }
  std::vector<TstUs> online;
  bundle_input::SensorStamper stamper(f.rig, clock::ImuSampleClockParams{});
  clock::LivePulsePairing pairing;
  bundle::BundleReader reader(f.dir);
  bundle::BundleRecord r;
  while (reader.next(r)) {
    if (r.kind == bundle::StreamKind::kCan) {
      timeserver::LoggedCanFrame logged;
      if (!timeserver::from_can_log_record(r.can, f.rig.time_server.ids, logged, nullptr)) continue;
      const auto out = stamper.on_can_frame(logged.frame, r.host_ns);
      if (out.pulse_seq) pairing.on_pulse(*out.pulse_seq, r.host_ns);
    } else if (r.kind == bundle::StreamKind::kImu && r.imu.message.mid == xsens::mid::kMtData2) {
      xsens::Mtdata2Values values;
      ImuSample sample;
      if (!xsens::parse_mtdata2(r.imu.message.payload, values).ok()) continue;
      if (!xsens::imu_sample_from_mtdata2(values, r.host_ns, sample).ok()) continue;
      const auto seq = pairing.pair(sample.packet_counter, r.host_ns + 6'000'000);
      if (seq && r.imu.paired && *seq != r.imu.pulse_seq) {
        ADD_FAILURE() << "message " << sample.packet_counter << " paired to pulse " << *seq << ", the recording says "
                      << r.imu.pulse_seq;
      }
      if (!seq) continue;
      if (const auto stamped = stamper.stamp_imu(sample, *seq)) online.push_back(stamped->tst_us);
    }
  }
  EXPECT_EQ(online, offline);
  EXPECT_EQ(pairing.stats().reanchors, 0U);
}

TEST(PipelineStage, OnlinePosesAreTheOfflineOdometrysAndNoPacketAllocates) {
  const Fixture& f = office();
  DaemonHealth health;
  DaemonRings rings(RingSizes{});
  const PipelineRun online = run_pipeline(f, health, rings);
  const std::vector<odometry::OdometryResult> offline = run_offline(f);
  ASSERT_GT(online.poses.size(), 550U);  // 60 s at 10 Hz, less the first ~0.8 s (no PPS yet) and the ends
  // Offline drains the last sweep at the end of input; online keeps it until the next rotation.
  ASSERT_GE(offline.size(), online.poses.size());
  std::size_t matched = 0;
  double worst_m = 0;
  for (const PoseItem& p : online.poses) {
    const auto it = std::find_if(offline.begin(), offline.end(),
                                 [&](const odometry::OdometryResult& o) { return o.stamp_tst_us == p.tst_us; });
    if (it == offline.end()) continue;
    ++matched;
    worst_m = std::max(worst_m, (it->T_map_base.translation() - p.position).norm());
  }
  EXPECT_EQ(matched, online.poses.size());
  std::printf("online vs offline: %zu poses, worst position difference %.4f m\n", matched, worst_m);
  // The same samples reach the same front end in the same order (counts and stamps equal, see the
  // test above), and the mount calibration's solves, on a thread of their own online, are decided on
  // the same sweep as inline: the poses are the same bit for bit.
  EXPECT_EQ(worst_m, 0.0) << "online and offline poses differ by up to " << worst_m << " m";
  EXPECT_GT(online.datagrams, 85000U);
  EXPECT_GT(online.rotation_calls, 1100U);
  EXPECT_EQ(online.datagram_calls_with_allocations, 0U)
      << "of " << online.datagrams << " datagrams, " << online.rotation_calls << " of which finished a rotation";
}

// A lidar whose header clock is not the time server's (an RS-16 that never got PPS and GPRMC
// starts at 2017): flagged unsynced, warned once, its scans stamped from the receive time on the
// TST timeline, and the odometry goes on with both lidars.
TEST(PipelineStage, UnsyncedLidarIsFlaggedAndStampedFromReceiveTime) {
  const Fixture& f = office();
  DaemonHealth health;
  DaemonRings rings(RingSizes{});
  const auto to_2017 = [](int lidar, std::span<std::uint8_t> bytes) {
    // MSOP header RSTimestampYMD: year - 2000 at byte 20 (sensors.md §1); DIFOP's at 303.
    if (lidar == 1 && bytes.size() == 1248 && bytes[0] == 0x55) bytes[20] = 17;
    if (lidar == 1 && bytes.size() == 1248 && bytes[0] == 0xA5) bytes[303] = 17;
  };
  const PipelineRun run = run_pipeline(f, health, rings, to_2017, 20'000'000'000);
  EXPECT_EQ(health.pipeline.lidar_sync[0].load(), static_cast<int>(LidarSyncState::kSynced));
  EXPECT_EQ(health.pipeline.lidar_sync[1].load(), static_cast<int>(LidarSyncState::kUnsynced));
  EXPECT_GT(health.pipeline.restamped_scans[1].load(), 150U);
  EXPECT_EQ(health.pipeline.restamped_scans[0].load(), 0U);
  std::vector<std::string> notices;
  while (Notice* n = rings.pipeline_notices.front()) {
    notices.emplace_back(n->text.data());
    rings.pipeline_notices.pop();
  }
  ASSERT_EQ(notices.size(), 1U);  // once, not per scan
  EXPECT_NE(notices[0].find("lidar lidar_t: header clock"), std::string::npos) << notices[0];
  EXPECT_GT(run.poses.size(), 150U);
  EXPECT_EQ(health.pipeline.lost.load(), 0U);
}

// A pipeline that fell behind loses datagrams at the ring (the receive thread drops them): the
// first datagram after the gap closes the rotation before it, which ended a second earlier. That
// is no clock off by a second: no lidar is called unsynced, no scan restamped, and the poses stay
// in time order (online_trajectory.tum is read by evo and armap-eval). Found under ASan, where
// an instrumented armapd falls behind on two cores.
TEST(PipelineStage, DatagramsLostWhileBehindAreNoClockError) {
  const Fixture& f = office();
  DaemonHealth health;
  DaemonRings rings(RingSizes{});
  const PipelineRun run = run_pipeline(f, health, rings, {}, 12'000'000'000, {5'000'000'000, 6'000'000'000});
  for (std::size_t lidar = 0; lidar < 2; ++lidar) {
    EXPECT_EQ(health.pipeline.lidar_sync[lidar].load(), static_cast<int>(LidarSyncState::kSynced)) << lidar;
    EXPECT_EQ(health.pipeline.restamped_scans[lidar].load(), 0U) << lidar;
  }
  ASSERT_GT(run.poses.size(), 80U);
  for (std::size_t i = 1; i < run.poses.size(); ++i) EXPECT_GT(run.poses[i].tst_us, run.poses[i - 1].tst_us) << i;
  while (Notice* n = rings.pipeline_notices.front()) {
    EXPECT_EQ(std::string(n->text.data()).find("header clock"), std::string::npos) << n->text.data();
    rings.pipeline_notices.pop();
  }
}

// NOT_COVERED_BY_TILTED from coverage, not only from a missing lidar: the floor around the operator
// is not covered at the start (the tilted fan meets it ~2 m ahead), is covered once the walk has
// gone on, and is not covered again where the operator walked while the tilted lidar was blocked.
TEST(PipelineStage, TheFloorTheTiltedLidarNeverSawIsFlagged) {
  const Fixture& f = office();
  const auto timeline = [](const PipelineRun& run) {
    std::string text;
    for (std::size_t i = 0; i < run.coverage.size(); i += 10) {
      text += std::to_string(run.coverage[i].uncovered_permille / 10) + (run.coverage[i].missing ? "m " : " ");
    }
    return text;
  };
  {
    DaemonHealth health;
    DaemonRings rings(RingSizes{});
    const PipelineRun run = run_pipeline(f, health, rings);
    ASSERT_GT(run.coverage.size(), 500U);
    EXPECT_TRUE(run.coverage.front().uncovered) << timeline(run);
    std::size_t uncovered_after_10_s = 0;
    for (std::size_t i = 100; i < run.coverage.size(); ++i) uncovered_after_10_s += run.coverage[i].uncovered;
    // The office walk goes forward (it turns, it never walks backwards): the flag is the exception.
    EXPECT_LT(uncovered_after_10_s, (run.coverage.size() - 100) / 10) << timeline(run);
    std::printf("office: uncovered share per second (%%): %s\n", timeline(run).c_str());
  }
  {
    // The tilted lidar blocked from ~20 s to ~40 s (its datagrams unreadable).
    std::uint64_t tilted_datagrams = 0;
    const auto block = [&](int lidar, std::span<std::uint8_t> bytes) {
      if (lidar != 1) return;
      ++tilted_datagrams;
      if (tilted_datagrams > 760 * 20 && tilted_datagrams < 760 * 40) bytes[0] = 0;
    };
    DaemonHealth health;
    DaemonRings rings(RingSizes{});
    const PipelineRun run = run_pipeline(f, health, rings, block);
    // The first sweeps with both lidars again: the operator stands where only the horizontal lidar
    // looked, and the flag says so for coverage (the lidar is not missing any more).
    std::size_t first_back = 0;
    for (std::size_t i = 1; i < run.coverage.size(); ++i) {
      if (run.coverage[i - 1].missing && !run.coverage[i].missing) first_back = i;
    }
    ASSERT_GT(first_back, 150U) << timeline(run);
    EXPECT_TRUE(run.coverage[first_back].uncovered) << timeline(run);
    std::printf("tilted blocked 20-40 s: uncovered share per second (%%, m = missing): %s\n", timeline(run).c_str());
  }
}

}  // namespace
}  // namespace armap::daemon
