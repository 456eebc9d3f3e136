// armapd's parts, owned in one place: the rings, the health counters, the stages (one per
// thread) and the threads themselves, started with the rig file's priorities and CPUs.
//
//   receive ──► lidar ring ──► pipeline ──► poses, previews ──► DDS ──► pad
//   IMU ───────► sample ring ──┘   │
//   time server ► frame ring ──────┘
//   receive, IMU, time server ──► recorder rings ──► recorder ──► capture bundle
//   DDS (pad commands) ──► capture requests ──► time server (capture sequence) ──► results
//                     └──► session control ──► recorder
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "armap/config/rig_config.hpp"
#include "armap/daemon/daemon_health.hpp"
#include "armap/daemon/daemon_rings.hpp"
#include "armap/daemon/dds_stage.hpp"
#include "armap/daemon/imu_stage.hpp"
#include "armap/daemon/lidar_receive_stage.hpp"
#include "armap/daemon/pipeline_stage.hpp"
#include "armap/daemon/recorder_stage.hpp"
#include "armap/daemon/session_control.hpp"
#include "armap/daemon/time_server_stage.hpp"
#include "armap/daemon/watchdog_gate.hpp"

namespace armap::daemon {

struct DaemonOptions {
  std::string rig_path;
  std::string rig_text;          // the rig file as read, for the manifest
  std::string record_dir;        // --record: start a session into this folder at once
  std::string pose_log;          // --pose-log: every online pose as TUM
  std::string software_version;  // "armapd 0.1.0 (git ...)"
  bool dds = true;
};

class Daemon {
 public:
  // Opens every sensor link (throws with the link named when one cannot be opened). Nothing runs
  // until start().
  Daemon(const config::RigConfig& rig, DaemonOptions options);
  ~Daemon();

  // Starts the threads, each with its rig settings; `log` gets one line per setting refused.
  void start(const std::function<void(NoticeLevel, const std::string&)>& log);
  // Asks every thread to finish (the recorder closes the bundle clean) and joins them.
  void stop();

  SessionControl& session() { return session_; }
  const DaemonHealth& health() const { return health_; }
  // Moves the threads' notices to `log` (the supervisor calls this often).
  void drain_notices(const std::function<void(NoticeLevel, const std::string&)>& log);
  // True when every stage made progress since the last call (the systemd watchdog's condition).
  bool all_stages_progressed() { return watchdog_.all_progressed(); }
  std::string stalled_stages() const { return watchdog_.stalled_names(); }
  // After stop(): drops per stage, pose latency, CPU and memory of the run, one line each.
  std::vector<std::string> run_summary() const;

 private:
  config::RigConfig rig_;
  DaemonOptions options_;
  DaemonHealth health_;
  std::unique_ptr<DaemonRings> rings_;
  SessionControl session_;
  std::atomic<bool> recording_{false};
  std::atomic<bool> stop_inputs_{false}, stop_pipeline_{false}, stop_recorder_{false}, stop_dds_{false};
  std::unique_ptr<LidarReceiveStage> receive_;
  std::unique_ptr<ImuStage> imu_;
  std::unique_ptr<TimeServerStage> time_server_;
  std::unique_ptr<PipelineStage> pipeline_;
  std::unique_ptr<RecorderStage> recorder_;
  std::unique_ptr<DdsStage> dds_;
  std::vector<std::thread> input_threads_;
  std::thread pipeline_thread_, recorder_thread_, dds_thread_;
  WatchdogGate watchdog_;
  HostNs started_mono_ns_ = 0;
};

}  // namespace armap::daemon
