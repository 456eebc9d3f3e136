#include "watch_view.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <numbers>
#include <string_view>

#include "armap/daemon/dds/fields.hpp"
#include "armap/daemon/dds/message_names.hpp"

namespace armap::tools::pad {

namespace dds = daemon::dds;

namespace {

// printf into a std::string of the length it needs (checked by the compiler like printf).
__attribute__((format(printf, 1, 2))) std::string format(const char* fmt, ...) {
  std::va_list args;
  va_start(args, fmt);
  std::va_list again;
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, fmt, args);
  va_end(args);
  std::string text(n > 0 ? static_cast<std::size_t>(n) : 0U, '\0');
  if (n > 0) std::vsnprintf(text.data(), text.size() + 1, fmt, again);
  va_end(again);
  return text;
}

std::string yes_no(bool v) { return v ? "yes" : "no"; }

std::string drops_text(const armap_msg_DropCounts& d) {
  return format("drops kernel %llu pipeline %llu recorder %llu", static_cast<unsigned long long>(d.kernel),
                static_cast<unsigned long long>(d.pipeline), static_cast<unsigned long long>(d.recorder));
}

// Yaw in degrees of a quaternion x y z w (Rz(yaw) Ry(pitch) Rx(roll), ARCHITECTURE conventions).
double yaw_deg(const double (&q)[4]) {
  const double siny = 2.0 * (q[3] * q[2] + q[0] * q[1]);
  const double cosy = 1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]);
  return std::atan2(siny, cosy) * 180.0 / std::numbers::pi;
}

std::string duration_text(double s) {
  if (s < 60) return format("%.0f s", s);
  if (s < 3600) return format("%.0f min %02.0f s", std::floor(s / 60), std::fmod(s, 60));
  return format("%.0f h %02.0f min", std::floor(s / 3600), std::floor(std::fmod(s, 3600) / 60));
}

}  // namespace

std::string human_bytes(std::uint64_t bytes) {
  static constexpr const char* kUnits[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  double v = static_cast<double>(bytes);
  std::size_t unit = 0;
  while (v >= 1024.0 && unit + 1 < std::size(kUnits)) {
    v /= 1024.0;
    ++unit;
  }
  return unit == 0 ? format("%llu B", static_cast<unsigned long long>(bytes)) : format("%.1f %s", v, kUnits[unit]);
}

std::string state_line(const armap_msg_DaemonState& s) {
  std::string line = format("seq=%llu rig=%s session=%s bytes=%llu", static_cast<unsigned long long>(s.seq),
                            std::string(dds::get_string(s.rig_name)).c_str(), dds::session_state_name(s.session).c_str(),
                            static_cast<unsigned long long>(s.recording_bytes));
  for (const armap_msg_LidarHealth& l : dds::view_sequence(s.lidars)) {
    line += format(" %s=%.0fpkt/s,%s", std::string(dds::get_string(l.id)).c_str(), static_cast<double>(l.packets_per_s),
                   dds::lidar_sync_name(l.sync).c_str());
  }
  line += " imu=" + dds::imu_state_name(s.imu.state);
  std::string flags;
  for (const armap_msg_GuidanceEntry& g : dds::view_sequence(s.guidance)) {
    flags += (flags.empty() ? "" : ",") + dds::guidance_flag_name(g.flag);
  }
  line += " guidance=" + (flags.empty() ? std::string("none") : flags);
  return line;
}

std::string render_screen(const WatchModel& m, const std::string& rig_label, std::uint32_t domain,
                          const ScreenStyle& style) {
  const std::string bold_red = style.colour ? "\x1b[1;31m" : "";
  const std::string plain = style.colour ? "\x1b[0m" : "";
  std::string out = format("armap-pad  rig %s  DDS domain %u  daemons seen %u\n", rig_label.c_str(), domain, m.daemons);
  if (!m.state) {
    out += "waiting for the daemon's state...\n";
  } else {
    const armap_msg_DaemonState& s = **m.state;
    out += format("state seq %llu, %.1f s old%s\n", static_cast<unsigned long long>(s.seq), m.state_age_s,
                  m.state_age_s > 3.0 ? "  (no news: daemon gone or link down?)" : "");
    out += format("session   %-10s %s  %s recorded in %s, disk free %s\n", dds::session_state_name(s.session).c_str(),
                  std::string(dds::get_string(s.bundle_path)).c_str(), human_bytes(s.recording_bytes).c_str(),
                  duration_text(s.recording_duration_s).c_str(), human_bytes(s.disk_free_bytes).c_str());
    for (const armap_msg_LidarHealth& l : dds::view_sequence(s.lidars)) {
      out += format("lidar     %-10s %6.0f pkt/s %-8s lost %llu, %s\n", std::string(dds::get_string(l.id)).c_str(),
                    static_cast<double>(l.packets_per_s), dds::lidar_sync_name(l.sync).c_str(),
                    static_cast<unsigned long long>(l.lost_packets), drops_text(l.drops).c_str());
    }
    out += format("imu       %-10s %6.0f Hz, garbage %s, stamp +-%.0f us\n", dds::imu_state_name(s.imu.state).c_str(),
                  static_cast<double>(s.imu.samples_per_s), human_bytes(s.imu.garbage_bytes).c_str(),
                  static_cast<double>(s.imu.stamp_uncertainty_us));
    out += format("time      PPS %s, holdover %s, GNSS %s (%u satellites), %.0f pulses/s, %llu pulse frames lost\n",
                  yes_no(s.time_sync.pps_seen).c_str(), yes_no(s.time_sync.holdover).c_str(),
                  s.time_sync.gnss_locked ? "locked" : "not locked", static_cast<unsigned>(s.time_sync.satellites),
                  static_cast<double>(s.time_sync.pulses_per_s),
                  static_cast<unsigned long long>(s.time_sync.lost_pulse_frames));
    out += format("camera    %s, captures %u ok, %u failed\n", s.camera.ready ? "ready" : "NOT READY", s.camera.captures_ok,
                  s.camera.captures_failed);
    out += format("odometry  %s, %llu sweeps, %llu degenerate, %llu lost\n",
                  dds::filter_state_name(s.odometry.filter).c_str(), static_cast<unsigned long long>(s.odometry.sweeps),
                  static_cast<unsigned long long>(s.odometry.degenerate),
                  static_cast<unsigned long long>(s.odometry.lost));
    out += format("recorder  backlog %.0f %%, fsync lag %.0f ms, %llu write errors\n",
                  100.0 * static_cast<double>(s.recorder.backlog_fraction), static_cast<double>(s.recorder.fsync_lag_ms),
                  static_cast<unsigned long long>(s.recorder.write_errors));
    const auto guidance = dds::view_sequence(s.guidance);
    if (guidance.empty()) {
      out += "guidance  none: all is well\n";
    } else {
      for (const armap_msg_GuidanceEntry& g : guidance) {
        const double for_s = static_cast<double>(s.host_time_ns - g.since_host_ns) * 1e-9;
        out += bold_red + "! " + dds::guidance_flag_name(g.flag) + plain + "  " + std::string(dds::get_string(g.reason)) +
               format(" (for %s)\n", duration_text(std::max(0.0, for_s)).c_str());
      }
    }
  }
  if (m.pose) {
    const armap_msg_PoseSample& p = *m.pose;
    out += format("pose      sweep %llu  x %.2f y %.2f z %.2f m  yaw %.0f deg  %s  latency %.0f ms\n",
                  static_cast<unsigned long long>(p.sweep), p.position[0], p.position[1], p.position[2],
                  yaw_deg(p.orientation), dds::pose_health_name(p.health).c_str(), static_cast<double>(p.latency_ms));
  } else {
    out += "pose      none yet\n";
  }
  out += format("coverage  %zu cells of %.2f m seen, %llu previews (%llu missed), '#' map '.' walked '@' here\n",
                m.sketch.cells(), CoverageSketch::kCellM, static_cast<unsigned long long>(m.previews),
                static_cast<unsigned long long>(m.previews_missed));
  const std::string border = "+" + std::string(static_cast<std::size_t>(style.sketch_cols), '-') + "+\n";
  out += border;
  for (const std::string& row : m.sketch.render(style.sketch_cols, style.sketch_rows)) out += "|" + row + "|\n";
  out += border;
  return out;
}

}  // namespace armap::tools::pad
