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
  }
  return "?";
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
