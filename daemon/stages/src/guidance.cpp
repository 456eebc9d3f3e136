#include "armap/daemon/guidance.hpp"

#include <cstdarg>
#include <cstdio>

namespace armap::daemon {
namespace {

// The IMU sends 100 messages/s; half a second without one is past any serial hiccup.
constexpr double kImuSilentS = 0.5;
// The time server sends TS_PPS once a second: two missed are a bus or a board problem, not a
// lost frame (rig.md: frames can be lost, the pulses carry the timeline through one second).
constexpr double kPpsSilentS = 2.5;
// Sensors get this long after the start to appear before their silence is news.
constexpr double kStartGraceS = 3.0;

__attribute__((format(printf, 1, 2))) std::string format(const char* fmt, ...) {
  char text[200];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(text, sizeof text, fmt, args);
  va_end(args);
  return text;
}

}  // namespace

const char* to_string(GuidanceFlag flag) {
  switch (flag) {
    case GuidanceFlag::kWalkingTooFast:
      return "walking_too_fast";
    case GuidanceFlag::kLidarSilent:
      return "lidar_silent";
    case GuidanceFlag::kLidarUnsynced:
      return "lidar_unsynced";
    case GuidanceFlag::kImuGone:
      return "imu_gone";
    case GuidanceFlag::kDegenerateStretch:
      return "degenerate_stretch";
    case GuidanceFlag::kNotCoveredByTilted:
      return "not_covered_by_tilted";
    case GuidanceFlag::kDiskLow:
      return "disk_low";
    case GuidanceFlag::kDiskTooSlow:
      return "disk_too_slow";
    case GuidanceFlag::kDrops:
      return "drops";
    case GuidanceFlag::kTimeServerSilent:
      return "time_server_silent";
    case GuidanceFlag::kLidarPackets:
      return "lidar_packets";
    case GuidanceFlag::kImuLineErrors:
      return "imu_line_errors";
    case GuidanceFlag::kTimeFramesLost:
      return "time_frames_lost";
    case GuidanceFlag::kCaptureFailed:
      return "capture_failed";
  }
  return "?";
}

namespace {

FaultCounters counters_of(const HealthSnapshot& s) {
  FaultCounters c;
  for (const LidarSnapshot& l : s.lidars) {
    c.lost.push_back(l.lost_packets);
    c.bad.push_back(l.bad_packets);
    c.duplicate.push_back(l.duplicate_packets);
    c.reordered.push_back(l.reordered_packets);
  }
  c.foreign = s.unknown_sender;
  c.imu_garbage = s.imu_garbage_bytes;
  c.imu_bad_checksums = s.imu_bad_checksums;
  c.imu_wake_ups = s.imu_wake_ups;
  c.lost_pps = s.lost_pps;
  c.lost_pulses = s.lost_pulses;
  return c;
}

std::uint64_t grown(std::uint64_t now, std::uint64_t then) { return now > then ? now - then : 0; }

std::vector<std::uint64_t> grown(const std::vector<std::uint64_t>& now, const std::vector<std::uint64_t>& then) {
  std::vector<std::uint64_t> out(now.size(), 0);
  for (std::size_t i = 0; i < now.size() && i < then.size(); ++i) out[i] = grown(now[i], then[i]);
  return out;
}

// "120 lost, 15 damaged" from the non-zero parts; `total` counts what they add up to.
void add_part(std::string& text, std::uint64_t n, const char* what, std::uint64_t* total = nullptr) {
  if (n == 0) return;
  if (!text.empty()) text += ", ";
  text += std::to_string(n) + " " + what;
  if (total != nullptr) *total += n;
}

const char* plural(std::uint64_t n, const char* one, const char* many) { return n == 1 ? one : many; }

}  // namespace

FaultCounters RecentGrowth::update(HostNs now, const FaultCounters& counters, double window_s) {
  const auto window = static_cast<HostNs>(window_s * 1e9);
  // One sample per ~100 ms is plenty for a 2 s window and keeps the list short at any call rate.
  if (samples_.empty() || now - samples_.back().first >= 100'000'000) samples_.emplace_back(now, counters);
  // Drop samples while the next one is old enough to be the baseline.
  while (samples_.size() > 1 && now - samples_[1].first >= window) samples_.erase(samples_.begin());
  const FaultCounters& then = samples_.front().second;
  FaultCounters d;
  d.lost = grown(counters.lost, then.lost);
  d.bad = grown(counters.bad, then.bad);
  d.duplicate = grown(counters.duplicate, then.duplicate);
  d.reordered = grown(counters.reordered, then.reordered);
  d.foreign = grown(counters.foreign, then.foreign);
  d.imu_garbage = grown(counters.imu_garbage, then.imu_garbage);
  d.imu_bad_checksums = grown(counters.imu_bad_checksums, then.imu_bad_checksums);
  d.imu_wake_ups = grown(counters.imu_wake_ups, then.imu_wake_ups);
  d.lost_pps = grown(counters.lost_pps, then.lost_pps);
  d.lost_pulses = grown(counters.lost_pulses, then.lost_pulses);
  return d;
}

std::vector<GuidanceItem> GuidanceTracker::update(const HealthSnapshot& s, const HealthSnapshot* prev,
                                                  std::int64_t min_free_disk_mb) {
  std::vector<GuidanceItem> out;
  const auto hold = [&](GuidanceFlag flag, std::string reason) {
    for (GuidanceItem& g : out) {
      if (g.flag == flag) {  // one entry per flag: reasons of several lidars joined
        g.reason += "; " + reason;
        return;
      }
    }
    out.push_back({flag, std::move(reason), 0});
  };
  const bool after_grace = s.uptime_s > kStartGraceS;

  if (s.walking_too_fast) hold(GuidanceFlag::kWalkingTooFast, "slow down: too fast for a sharp map (de-skew)");
  for (const LidarSnapshot& l : s.lidars) {
    if (l.silent_s < 0 && after_grace) {
      hold(GuidanceFlag::kLidarSilent, "lidar " + l.id + ": no packet since the start (power, cable, IP address?)");
    } else if (l.silent_s > kLidarSilentS) {
      hold(GuidanceFlag::kLidarSilent, "lidar " + l.id + format(": no packet for %.1f s", l.silent_s));
    }
    if (l.sync == LidarSyncState::kUnsynced) {
      hold(GuidanceFlag::kLidarUnsynced, "lidar " + l.id + ": clock not synced to the time server (PPS/GPRMC)");
    }
  }
  if (after_grace && s.imu_state != ImuLinkState::kMeasuring) {
    const char* what = s.imu_state == ImuLinkState::kConfiguring ? "not answering its configuration" : "not connected";
    std::string reason = std::string("IMU ") + what;
    if (s.imu_configure_failures > 0) reason += format(" (%.0f attempts failed; retrying)", static_cast<double>(s.imu_configure_failures));
    hold(GuidanceFlag::kImuGone, reason + "; lidars are still recorded");
  } else if (s.imu_silent_s > kImuSilentS) {
    hold(GuidanceFlag::kImuGone, format("IMU silent for %.1f s", s.imu_silent_s));
  }
  if (s.pps_silent_s > kPpsSilentS || (s.pps_silent_s < 0 && after_grace)) {
    const std::string since = s.pps_silent_s < 0 ? "since the start" : format("for %.1f s", s.pps_silent_s);
    hold(GuidanceFlag::kTimeServerSilent, "time server: no PPS frame " + since +
                                              " (CAN bus or board?): new samples cannot be dated; recording goes on");
  }
  if (s.degenerate_now) {
    hold(GuidanceFlag::kDegenerateStretch,
         "corridor-like stretch: the odometry holds some directions at its prior; walk on steadily");
  }
  if (s.tilted_missing) {
    hold(GuidanceFlag::kNotCoveredByTilted, "the tilted lidar is missing from the latest sweeps");
  } else if (s.tilted_uncovered) {
    hold(GuidanceFlag::kNotCoveredByTilted,
         format("the tilted lidar has not scanned %.0f %% of the floor around you: walk forward through this place "
                "(walking backwards or sideways leaves it unscanned)",
                100.0 * s.tilted_uncovered_share));
  }
  const double limit = static_cast<double>(min_free_disk_mb) * 1048576.0;
  if (s.disk_low) {
    hold(GuidanceFlag::kDiskLow, format("disk almost full: %.0f MB free (limit %.0f MB)", static_cast<double>(s.free_bytes) / 1048576.0,
                                        static_cast<double>(min_free_disk_mb)));
  } else if (s.recorder == RecorderState::kRecording && s.free_bytes > 0 && static_cast<double>(s.free_bytes) < 2 * limit) {
    hold(GuidanceFlag::kDiskLow, format("disk filling: %.0f MB free, the session stops at %.0f MB",
                                        static_cast<double>(s.free_bytes) / 1048576.0, static_cast<double>(min_free_disk_mb)));
  }
  if (s.disk_slow) {
    hold(GuidanceFlag::kDiskTooSlow, format("the disk is not keeping up: recorder backlog %.0f %%", 100.0 * s.backlog_fraction));
  }
  // Faults seen in the counters lately (kRecentS): lidar datagrams, the IMU's line, time frames.
  const FaultCounters recent = recent_.update(s.host_ns, counters_of(s), kRecentS);
  for (std::size_t i = 0; i < s.lidars.size() && i < recent.lost.size(); ++i) {
    std::string parts;
    std::uint64_t n = 0;
    add_part(parts, recent.lost[i], "lost", &n);
    add_part(parts, recent.bad[i], "damaged", &n);
    add_part(parts, recent.duplicate[i], "duplicated", &n);
    add_part(parts, recent.reordered[i], "out of order", &n);
    if (!parts.empty()) {
      hold(GuidanceFlag::kLidarPackets, "lidar " + s.lidars[i].id + ": " + parts + " " + plural(n, "datagram", "datagrams") +
                                            format(" in the last %.0f s (cable, switch?)", kRecentS));
    }
  }
  if (recent.foreign > 0) {
    hold(GuidanceFlag::kLidarPackets,
         format("%.0f %s on the lidar ports from %s, no lidar of the rig: ignored (another device on the lidar network?)",
                static_cast<double>(recent.foreign), plural(recent.foreign, "datagram", "datagrams"),
                s.unknown_sender_ip.c_str()));
  }
  {
    std::string parts;
    add_part(parts, recent.imu_garbage, plural(recent.imu_garbage, "garbage byte", "garbage bytes"));
    add_part(parts, recent.imu_bad_checksums,
             plural(recent.imu_bad_checksums, "message with a bad checksum", "messages with a bad checksum"));
    if (!parts.empty()) hold(GuidanceFlag::kImuLineErrors, "IMU line: " + parts + format(" in the last %.0f s (connector, cable?)", kRecentS));
    if (recent.imu_wake_ups > 0) {
      hold(GuidanceFlag::kImuLineErrors, "IMU rebooted (WakeUp mid-session: power brown-out?): configured again");
    }
  }
  {
    std::string parts;
    std::uint64_t n = 0;
    add_part(parts, recent.lost_pps, "PPS", &n);
    add_part(parts, recent.lost_pulses, "IMU pulse", &n);
    if (!parts.empty()) {
      hold(GuidanceFlag::kTimeFramesLost, "time server: " + parts + " " + plural(n, "frame", "frames") +
                                              format(" lost in the last %.0f s; the timeline carries on", kRecentS));
    }
    // A PPS is due every second: one more than half a second late is lost (or the bus is going).
    if (s.pps_silent_s > 1.5 && s.pps_silent_s <= kPpsSilentS) {
      hold(GuidanceFlag::kTimeFramesLost, format("time server: no PPS frame for %.1f s", s.pps_silent_s));
    }
  }
  if (!s.capture_failure.empty() && s.capture_failure_age_s >= 0 && s.capture_failure_age_s < kCaptureFailureShownS) {
    hold(GuidanceFlag::kCaptureFailed, s.capture_failure + "; capture again");
  }
  if (prev != nullptr && s.total_drops > prev->total_drops) {
    hold(GuidanceFlag::kDrops, format("%.0f items dropped in the last %.1f s (a stage is behind)",
                                      static_cast<double>(s.total_drops - prev->total_drops),
                                      static_cast<double>(s.host_ns - prev->host_ns) * 1e-9));
  }

  std::map<GuidanceFlag, HostNs> since;
  for (GuidanceItem& g : out) {
    const auto it = since_.find(g.flag);
    g.since_host_ns = it != since_.end() ? it->second : s.host_ns;
    since[g.flag] = g.since_host_ns;
  }
  since_ = std::move(since);
  return out;
}

}  // namespace armap::daemon
