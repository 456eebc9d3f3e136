#include "fake_rig.hpp"

#include <cmath>
#include <numbers>

#include "armap/daemon/dds/fields.hpp"
#include "armap/daemon/dds/message_names.hpp"

namespace armap::test {

namespace dds = daemon::dds;

namespace {

// The walk: a circle of 5 m radius at 1 m/s, counter-clockwise from (5, 0), facing along it.
constexpr double kRadiusM = 5.0;
constexpr double kSpeedMps = 1.0;
constexpr double kWallRadiusM = 8.0;  // the room the preview sees: a round wall around the walk

double heading(double t_s) { return kSpeedMps * t_s / kRadiusM; }

std::int64_t tst_us(double t_s) { return static_cast<std::int64_t>(std::llround(t_s * 1e6)); }

}  // namespace

dds::CommandResultData FakeRig::handle(const dds::CommandRequest& request, double t_s, std::string& log) {
  dds::CommandResultData r;
  r.request_id = request.request_id;
  r.kind = request.kind;
  const std::string what = std::string(dds::command_kind_name(request.kind)) + " request " +
                           std::to_string(request.request_id);
  switch (request.kind) {
    case dds::CommandKind::kStartSession:
      if (recording_) {
        r.reason = "already recording " + bundle_path_;
        break;
      }
      recording_ = true;
      recording_since_s_ = t_s;
      ++sessions_;
      bundle_path_ = "/fake/bundles/" + (request.argument.empty() ? "session-" + std::to_string(sessions_)
                                                                  : request.argument);
      r.ok = true;
      r.bundle_path = bundle_path_;
      break;
    case dds::CommandKind::kStopSession:
      r.ok = true;
      r.reason = recording_ ? "" : "was not recording";
      r.bundle_path = bundle_path_;
      recording_ = false;
      break;
    case dds::CommandKind::kCapture: {
      if (!recording_) {
        r.reason = "not recording";
        break;
      }
      r.ok = true;
      r.bundle_path = bundle_path_;
      r.capture.capture_id = ++captures_;
      r.capture.tst_us = tst_us(t_s);
      const double a = heading(t_s);
      r.capture.position = {kRadiusM * std::cos(a), kRadiusM * std::sin(a), 0.0};
      const double yaw = a + std::numbers::pi / 2;
      r.capture.orientation = {0.0, 0.0, std::sin(yaw / 2), std::cos(yaw / 2)};
      for (std::uint8_t lens = 0; lens < 4; ++lens) r.capture.lenses.push_back({lens, true, ""});
      break;
    }
  }
  log += (r.ok ? "acted " : "refused ") + what + (r.ok ? "" : ": " + r.reason) + "\n";
  return r;
}

void FakeRig::fill_state(armap_msg_DaemonState& s, std::uint64_t seq, std::int64_t host_ns, double t_s) const {
  s.seq = seq;
  s.host_time_ns = host_ns;
  s.session = recording_ ? armap_msg_SESSION_RECORDING : armap_msg_SESSION_IDLE;
  dds::set_string(s.bundle_path, recording_ ? bundle_path_ : "", "bundle path");
  const double recorded_s = recording_ ? t_s - recording_since_s_ : 0.0;
  s.recording_duration_s = recorded_s;
  s.recording_bytes = static_cast<std::uint64_t>(recorded_s * 2.5e6);  // two RS-16s and the rest
  s.disk_free_bytes = 200ULL << 30U;

  const auto lidars = dds::resize_sequence(s.lidars, 2, armap_msg_kMaxLidars);
  const char* ids[2] = {"lidar_h", "lidar_t"};
  for (std::size_t i = 0; i < 2; ++i) {
    armap_msg_LidarHealth& l = lidars[i];
    dds::set_string(l.id, ids[i], "lidar id");
    l.packets_per_s = 754.0F;
    l.datagrams_received = static_cast<std::uint64_t>(t_s * 754.0);
    l.drops = {0, 0, 0};
    l.sync = armap_msg_LIDAR_SYNCED;
    l.lost_packets = 0;
  }
  s.imu = {armap_msg_IMU_MEASURING, 100.0F, 0, 12.0F};
  s.time_sync = {true, false, true, 11, 100.0F, 0};
  s.camera = {true, captures_, 0};
  s.odometry = {static_cast<std::uint64_t>(t_s * 10.0), 0, 0, armap_msg_FILTER_TRACKING};
  s.recorder = {recording_ ? 0.02F : 0.0F, recording_ ? 35.0F : 0.0F, 0};

  const auto guidance = dds::resize_sequence(s.guidance, flags_.size(), armap_msg_kMaxGuidance);
  for (std::size_t i = 0; i < flags_.size(); ++i) {
    guidance[i].flag = flags_[i];
    dds::set_text(guidance[i].reason, "fake daemon raises " + dds::guidance_flag_name(flags_[i]));
    guidance[i].since_host_ns = since_host_ns_;
  }
}

void FakeRig::fill_pose(armap_msg_PoseSample& p, std::uint64_t sweep, double t_s) const {
  const double a = heading(t_s);
  p.sweep = sweep;
  p.tst_us = tst_us(t_s);
  p.position[0] = kRadiusM * std::cos(a);
  p.position[1] = kRadiusM * std::sin(a);
  p.position[2] = 0.0;
  const double yaw = a + std::numbers::pi / 2;
  p.orientation[0] = 0.0;
  p.orientation[1] = 0.0;
  p.orientation[2] = std::sin(yaw / 2);
  p.orientation[3] = std::cos(yaw / 2);
  p.health = armap_msg_POSE_OK;
  p.latency_ms = 40.0F;
}

void FakeRig::fill_preview(armap_msg_MapPreview& m, std::uint64_t seq, double t_s) const {
  // The part of the wall in front of the walker: 100 points over 60 degrees, at three heights.
  constexpr std::size_t kColumns = 100;
  m.seq = seq;
  m.tst_us = tst_us(t_s);
  const auto xyz = dds::resize_sequence(m.xyz, kColumns * 3 * 3, armap_msg_kMaxPreviewFloats);
  const double centre = heading(t_s);
  std::size_t k = 0;
  for (std::size_t c = 0; c < kColumns; ++c) {
    const double a = centre + (static_cast<double>(c) / kColumns - 0.5) * std::numbers::pi / 3;
    for (int h = 0; h < 3; ++h) {
      xyz[k++] = static_cast<float>(kWallRadiusM * std::cos(a));
      xyz[k++] = static_cast<float>(kWallRadiusM * std::sin(a));
      xyz[k++] = static_cast<float>(0.5 * h);
    }
  }
}

}  // namespace armap::test
