#include "armap/daemon/health_snapshot.hpp"

#include <algorithm>
#include <cstring>

#include "armap/io/udp_frame.hpp"
#include "armap/timeserver/ts_messages.hpp"

namespace armap::daemon {
namespace {

// -1: never. A stamp after `now` (the thread stored it after the caller read its clock) is age 0.
double age_s(std::uint64_t then_ns, HostNs now_ns) {
  if (then_ns == 0) return -1;
  return std::max(0.0, static_cast<double>(now_ns - static_cast<HostNs>(then_ns)) * 1e-9);
}

double rate(std::uint64_t now_count, std::uint64_t before_count, double dt_s) {
  return dt_s > 0 && now_count >= before_count ? static_cast<double>(now_count - before_count) / dt_s : 0.0;
}

}  // namespace

HealthSnapshot take_snapshot(const DaemonHealth& h, const config::RigConfig& rig, HostNs now_ns, HostNs started_ns,
                             const HealthSnapshot* prev) {
  HealthSnapshot s;
  s.host_ns = now_ns;
  s.uptime_s = static_cast<double>(now_ns - started_ns) * 1e-9;
  const double dt = prev ? static_cast<double>(now_ns - prev->host_ns) * 1e-9 : 0.0;
  for (std::size_t i = 0; i < rig.lidars.size() && i < kMaxLidars; ++i) {
    const LidarReceiveHealth& r = h.receive.lidars[i];
    LidarSnapshot l;
    l.id = rig.lidars[i].id;
    l.datagrams = read(r.datagrams);
    l.kernel_drops = read(r.kernel_drops);
    l.pipeline_drops = read(r.pipeline_drops);
    l.recorder_drops = read(r.recorder_drops);
    l.lost_packets = read(h.pipeline.lost_packets[i]);
    l.bad_packets = read(h.pipeline.bad_packets[i]);
    l.duplicate_packets = read(h.pipeline.duplicate_packets[i]);
    l.reordered_packets = read(h.pipeline.reordered_packets[i]);
    l.scans = read(h.pipeline.scans[i]);
    l.packets_per_s = prev && i < prev->lidars.size() ? rate(l.datagrams, prev->lidars[i].datagrams, dt) : 0.0;
    l.silent_s = age_s(read(r.last_host_ns), now_ns);
    l.sync = static_cast<LidarSyncState>(h.pipeline.lidar_sync[i].load(std::memory_order_relaxed));
    s.total_drops += l.kernel_drops + l.pipeline_drops + l.recorder_drops;
    s.lidars.push_back(std::move(l));
  }
  s.unknown_sender = read(h.receive.unknown_sender);
  if (s.unknown_sender > 0) {
    const auto ip = static_cast<std::uint32_t>(read(h.receive.last_unknown_ip));
    io::Ipv4Address a{};
    std::memcpy(a.data(), &ip, 4);
    s.unknown_sender_ip = io::format_ipv4(a);
  }

  s.imu_state = static_cast<ImuLinkState>(h.imu.state.load(std::memory_order_relaxed));
  const std::uint64_t samples = read(h.imu.samples);
  s.imu_samples_per_s = prev ? rate(samples, prev->imu_samples_raw_, dt) : 0.0;
  s.imu_samples_raw_ = samples;
  s.imu_silent_s = age_s(read(h.imu.last_sample_host_ns), now_ns);
  s.imu_drops = read(h.imu.pipeline_drops) + read(h.imu.recorder_drops);
  s.imu_configure_failures = read(h.imu.configure_failures);
  s.imu_garbage_bytes = read(h.imu.garbage_bytes);
  s.imu_bad_checksums = read(h.imu.bad_checksums);
  s.imu_wake_ups = read(h.imu.wake_ups);
  s.imu_disconnects = read(h.imu.disconnects);
  s.imu_stamp_uncertainty_us = static_cast<double>(read(h.pipeline.imu_stamp_uncertainty_ns)) / 1000.0;

  const TimeServerHealth& t = h.time_server;
  const auto flags = static_cast<std::uint8_t>(read(t.status_flags));
  s.pps_seen = read(t.pps) > 0;
  s.holdover = (flags & timeserver::kStatusHoldover) != 0;
  s.gnss_locked = (flags & timeserver::kStatusGnssLocked) != 0;
  s.camera_ready = (flags & timeserver::kStatusCameraReady) != 0;
  s.satellites = static_cast<int>(read(t.satellites));
  const std::uint64_t pulses = read(t.pulses);
  s.pulses_per_s = prev ? rate(pulses, prev->pulses_raw_, dt) : 0.0;
  s.pulses_raw_ = pulses;
  s.pps_silent_s = age_s(read(t.last_pps_host_ns), now_ns);
  s.can_drops = read(t.pipeline_drops) + read(t.recorder_drops);
  s.can_decode_errors = read(t.decode_errors);
  s.can_transport_errors = read(t.transport_errors);
  s.captures_ok = read(t.captures_ok);
  s.captures_failed = read(t.captures_failed);
  s.lost_pps = read(t.lost_pps);
  s.lost_pulses = read(t.lost_pulses);

  const PipelineHealth& p = h.pipeline;
  s.sweeps = read(p.sweeps);
  s.degenerate = read(p.degenerate);
  s.degraded = read(p.degraded);
  s.lost = read(p.lost);
  s.degenerate_now = read(p.degenerate_now) != 0;
  s.walking_too_fast = read(p.walking_too_fast) != 0;
  s.tilted_missing = read(p.tilted_missing) != 0;
  s.tilted_uncovered = read(p.tilted_uncovered) != 0;
  s.tilted_uncovered_share = static_cast<double>(read(p.tilted_uncovered_permille)) / 1000.0;
  s.imu_stamped = read(p.imu_stamped);
  s.imu_unpaired = read(p.imu_unpaired);

  const RecorderHealth& r = h.recorder;
  s.recorder = static_cast<RecorderState>(r.state.load(std::memory_order_relaxed));
  s.bundle_dir = r.bundle_dir();
  s.recorder_error = r.last_error();
  s.recording_bytes = read(r.bytes);
  s.free_bytes = read(r.free_bytes);
  s.write_errors = read(r.write_errors);
  if (s.recorder == RecorderState::kRecording) s.recording_s = age_s(read(r.started_host_ns), now_ns);
  s.backlog_fraction = static_cast<double>(read(r.backlog_permille)) / 1000.0;
  const std::uint64_t unsynced = read(r.oldest_unsynced_host_ns);
  if (s.recorder == RecorderState::kRecording && unsynced != 0) s.fsync_lag_ms = age_s(unsynced, now_ns) * 1e3;
  s.disk_low = read(r.disk_low) != 0;
  s.disk_slow = read(r.disk_slow) != 0;
  s.total_drops += s.imu_drops + s.can_drops + read(p.pose_drops);
  return s;
}

}  // namespace armap::daemon
