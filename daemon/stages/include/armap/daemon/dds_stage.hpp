// The DDS thread: everything the operator's pad sees and asks, and the online pose log.
//   poses ring    -> PoseHistory, --pose-log (TUM), PoseSample topic
//   previews ring -> MapPreview topic
//   DaemonHealth  -> HealthSnapshot + guidance -> DaemonState topic at daemon.status_rate_hz,
//                    and at once when a guidance flag appears or clears
//   Command topic -> START/STOP: SessionControl (the recorder answers); CAPTURE: refused with the
//                    reason when not recording, else a request to the time-server thread, answered
//                    when its result and the pose at its TST are known
// Runs without DDS (DaemonOptions::dds false, or tests) for the pose log alone.
#pragma once

#include <array>
#include <atomic>
#include <deque>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "armap/config/rig_config.hpp"
#include "armap/daemon/daemon_health.hpp"
#include "armap/daemon/daemon_rings.hpp"
#include "armap/daemon/guidance.hpp"
#include "armap/daemon/latency_histogram.hpp"
#include "armap/daemon/health_snapshot.hpp"
#include "armap/daemon/pose_history.hpp"
#include "armap/daemon/session_control.hpp"

namespace armap::io {
class TumWriter;
}  // namespace armap::io

namespace armap::daemon {

namespace dds {
class DdsBridge;
struct CommandRequest;
struct CommandResultData;
}  // namespace dds

struct DdsStageOptions {
  bool enabled = true;   // false: no participant (pose log only)
  std::string pose_log;  // TUM file of every online pose ("" = none)
};

class DdsStage {
 public:
  // Creates the participant (throws dds::DdsError / std::invalid_argument with the reason).
  DdsStage(const config::RigConfig& rig, DdsStageOptions options, DaemonRings& rings, DaemonHealth& health,
           SessionControl& session);
  ~DdsStage();

  void run(const std::atomic<bool>& stop);
  // From another thread: ends the DDS thread's wait at once (a pose is ready).
  void wake();
  // "pose latency p50 4.1 ms, p99 12.0 ms, max 30.2 ms over 600 sweeps": from the kernel receive
  // time of a sweep's newest datagram to its pose leaving on DDS; then the same from the instant
  // the sweep's last point was measured (its TST on the host clock through the host-TST model),
  // which adds the lidar's packet and network time. Call after run() returned.
  std::string latency_summary() const;
  const std::atomic<std::uint64_t>& heartbeat_counter() const { return heartbeat_; }

 private:
  struct PendingCapture {
    CaptureOutcome outcome;
    HostNs received_ns = 0;
  };
  void take_poses();
  void log_pose(const PoseItem& p);  // into --pose-log, in increasing time only
  void take_previews();
  void take_commands();
  void handle(const dds::CommandRequest& request);
  void take_session_answers();
  void take_capture_outcomes(HostNs now);
  void answer_capture(const PendingCapture& pending, const std::optional<Pose3d>& pose);
  void publish_state(HostNs now);
  void answer(const dds::CommandResultData& result);
  void log_security();

  config::RigConfig rig_;
  DdsStageOptions options_;
  DaemonRings& rings_;
  DaemonHealth& health_;
  SessionControl& session_;
  std::unique_ptr<dds::DdsBridge> bridge_;
  std::unique_ptr<io::TumWriter> pose_log_;  // TST seconds, T_map_base
  TstUs last_logged_pose_tst_us_ = std::numeric_limits<TstUs>::min();
  std::uint64_t poses_not_logged_ = 0;  // not after the last logged: left out of the TUM file
  PoseHistory poses_;
  std::deque<PendingCapture> pending_captures_;
  GuidanceTracker guidance_;
  std::optional<HealthSnapshot> previous_;
  std::vector<GuidanceFlag> published_flags_;
  std::uint64_t state_seq_ = 0, preview_seq_ = 0;
  HostNs started_ns_ = 0, next_state_ns_ = 0;
  std::atomic<std::uint64_t> heartbeat_{0};
  LatencyHistogram receive_to_pose_, measured_to_pose_;
  // The latest failed capture, for CAPTURE_FAILED (cleared by a capture that succeeds).
  std::string capture_failure_;
  HostNs capture_failure_ns_ = 0;
};

}  // namespace armap::daemon
