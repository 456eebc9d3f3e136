// The recorder thread: everything received, from the recorder's rings into a capture bundle
// (core/bundle's BundleWriter, the same writer the simulator uses): lidar datagrams framed as
// Ethernet/IPv4/UDP with their kernel receive times, the IMU's measurement bytes exactly as read,
// every time-server frame both ways, the camera's images and captures.jsonl, the manifest.
//
// imu.xbus must start with the answer to the first pulse in can.log (BundleReader pairs messages
// to pulses by counting from there, imu_pulse_pairing.hpp), so at a session's start the IMU bytes
// wait for the first pulse frame and begin at the first Xbus message read after it.
//
// fsync every daemon.fsync_period_ms (a power cut loses at most that much); free space checked
// every second, and below daemon.min_free_disk_mb the bundle is closed clean before the disk
// fills; a ring past half full says the disk is not keeping up (the pad is told at once).
#pragma once

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "armap/bundle/bundle_writer.hpp"
#include "armap/io/xbus_framer.hpp"
#include "armap/config/rig_config.hpp"
#include "armap/daemon/daemon_health.hpp"
#include "armap/daemon/daemon_rings.hpp"
#include "armap/daemon/receive_order_window.hpp"
#include "armap/daemon/session_control.hpp"

namespace armap::daemon {

struct RecorderOptions {
  std::string software_version;  // "armapd 0.1.0 (git ...)"
  std::string rig_yaml;          // the rig file's text, copied into the manifest
  std::string rig_source;
};

class RecorderStage {
 public:
  RecorderStage(const config::RigConfig& rig, RecorderOptions options, DaemonRings& rings, DaemonHealth& health,
                SessionControl& control, std::atomic<bool>& recording);
  ~RecorderStage();

  void run(const std::atomic<bool>& stop);
  // An extra file the daemon writes into the open bundle (online_trajectory.tum), listed in the
  // manifest at close. Thread-safe enough: called before the session starts.
  void register_extra_file(const std::string& relative_path) { extra_files_.push_back(relative_path); }
  // Opens a session on the calling thread before run() starts (armapd --record): the bundle is open
  // before any input thread exists, so the first datagram, message and frame received are recorded.
  // A session started by a request instead opens when the recorder thread takes it.
  SessionAnswer start_before_run(const std::string& dir);

 private:
  void handle_requests();
  SessionAnswer start(const SessionRequest& r);
  // Why `dir` cannot take a new session ("holds notes.txt": an entry that is not one of this
  // session's own files); empty when it is missing, empty, or holds only the session's own files.
  std::string why_not_a_session_folder(const std::string& dir) const;
  void stop_session(std::uint64_t request_id, const std::string& why);
  std::size_t drain(std::size_t max_items);
  void write_lidar(const LidarDatagramItem& item);
  void write_can(const CanFrameItem& item);
  bool write_imu(const ImuBytesItem& item);  // false: keep it (waiting for the first pulse)
  void write_capture(CaptureOutcome& outcome);
  void check_disk(HostNs now);
  void fail(const std::string& why);

  config::RigConfig rig_;
  RecorderOptions options_;
  DaemonRings& rings_;
  DaemonHealth& health_;
  SessionControl& control_;
  std::atomic<bool>& recording_;
  std::unique_ptr<bundle::BundleWriter> writer_;
  std::vector<std::string> extra_files_;
  ReceiveOrderWindow<LidarDatagramItem> lidar_order_;  // lidar.pcap in receive-time order
  ReceiveOrderWindow<CanFrameItem> can_order_{50'000'000, 256};  // can.log in host-time order
  std::vector<std::uint8_t> frame_;  // an Ethernet frame being built (reused)
  std::uint16_t ip_id_ = 0;
  std::optional<HostNs> first_pulse_host_ns_;
  std::unique_ptr<io::XbusFramer> imu_framer_;  // counts imu.xbus's messages for the manifest
  io::XbusMessage imu_message_;
  bool imu_started_ = false;
  HostNs last_sync_ns_ = 0, last_disk_check_ns_ = 0;
  std::uint64_t records_ = 0;
};

// Bundles under `root` left in state `recording` (a SIGKILL or power cut ended their session):
// each recovered to its last complete record and marked `recovered`. Returns one line per bundle.
std::vector<std::string> recover_interrupted_bundles(const std::string& root);

}  // namespace armap::daemon
