// One replay of a capture bundle into a daemon, through the daemon's real interfaces:
//   - lidar.pcap: every datagram over UDP from the lidar's address and port (LidarSender);
//   - imu.xbus: an MTi-3 emulator on a pty at the rig's imu.device, pulsed once per message at
//     the replay time of the message's pulse, right after that pulse's CAN frame;
//   - can.log: every ts->host frame into the daemon's CAN transport (time_server_end.hpp),
//     retried while the receiver's queue is full, never dropped;
//   - the time server's camera role, live: each HOST_CAM_TRIGGER from the daemon is answered with
//     TS_CAM_FIRED after the bundle's next capture's images are staged (capture_stager.hpp).
// All on one absolute schedule (replay_schedule.hpp), in BundleReader's host-time order.
//
// The daemon configures the emulator before any measurement byte can flow, so the schedule starts
// only once it has (wait_for_imu_configuration). If it never does within the timeout the replay
// goes on without IMU messages (lidars and CAN still tell a daemon test a lot) and says so in
// ImuReplayStats::configured; the daemon's own "IMU never answers" handling is tested with the
// emulator's answers = false, not here.
//
// One thread: the send loop waits for each due time in ppoll() on the CAN socket, so a trigger is
// answered within microseconds even while the loop is idle (waits under 50 µs are spun instead:
// a sleep costs more than that to wake from). The time server's frames and pulses queue behind a
// frame the daemon cannot take yet while the lidars go on (time_server_queue.hpp). The emulator
// runs its own thread.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>

#include "armap/bundle/bundle_reader.hpp"
#include "armap/config/rig_config.hpp"
#include "armap/replay/fault_plan.hpp"
#include "armap/replay/fault_spec.hpp"
#include "armap/replay/imu_stream.hpp"
#include "armap/replay/lidar_routes.hpp"
#include "armap/replay/replay_operator.hpp"
#include "armap/replay/replay_speed.hpp"
#include "armap/replay/replay_summary.hpp"

namespace armap::replay {

namespace detail {
struct TimeServerAction;
}

struct ReplayProgress {
  double fraction = 0;  // of the bundle's recorded span played
  std::uint64_t lidar_datagrams = 0, imu_messages = 0, can_frames = 0;
  std::uint64_t triggers_answered = 0;
  std::chrono::nanoseconds late_p99{0};
};

struct ReplaySessionOptions {
  std::string bundle_dir;
  // The bundle is read with the rig in its manifest (the addresses it was recorded with); with
  // rig_path, and a manifest that is missing or has no readable rig, with that file instead.
  std::string rig_path;
  config::RigConfig target_rig;  // the daemon's rig: addresses, imu.device, CAN transport, camera folder
  ReplaySpeed speed;
  std::chrono::milliseconds imu_configure_timeout{15000};
  // A CAN frame the daemon's end refuses this long (its queue stays full, or nobody is bound
  // there) aborts the replay: the daemon has stopped reading.
  std::chrono::milliseconds can_give_up{2000};
  // Faults to inject (fault_spec.hpp), at recorded times from the first record; their random bytes
  // come from fault_seed.
  std::vector<Fault> faults;
  std::uint32_t fault_seed = 1;
  // Where the bytes actually sent are logged (sent_log_files.hpp): the recording check reads them.
  // Empty: not logged (and the recording cannot be checked).
  std::string sent_log_dir;
  std::function<bool()> keep_going;                     // polled every 50 ms; false aborts (the daemon died)
  std::function<void(const ReplayProgress&)> progress;  // at most every 100 ms
};

class ReplaySession {
 public:
  // Opens the bundle, binds the lidar sockets and the time server's CAN end, and creates the
  // emulator (its pty link appears at imu.device now, so a daemon started afterwards finds it).
  // Throws std::runtime_error (and its kin: io::IoError, std::system_error) naming what failed.
  explicit ReplaySession(ReplaySessionOptions options);
  ~ReplaySession();
  ReplaySession(const ReplaySession&) = delete;
  ReplaySession& operator=(const ReplaySession&) = delete;

  const config::RigConfig& bundle_rig() const;
  const bundle::BundleOpenOptions& bundle_open_options() const { return open_options_; }
  const LidarRoutes& routes() const { return *routes_; }
  const ImuStream& imu_stream() const { return imu_; }

  // Waits (answering triggers) until the emulator has acknowledged GoToMeasurement, at most the
  // timeout; false: the daemon never configured the IMU. play() calls it if nobody did.
  bool wait_for_imu_configuration();
  // Plays the whole bundle (or until aborted) and returns what was sent.
  ReplaySummary play();
  // Keeps answering triggers for `duration` (before a daemon is stopped, so it can drain).
  void serve(std::chrono::milliseconds duration);
  // Keeps answering triggers while the operator is busy, at most `limit`; false when it still was.
  bool serve_while_operator_busy(std::chrono::milliseconds limit);

  // Who is told when the bundle's recorded capture requests come due (replay_operator.hpp); null:
  // nobody, they are skipped. Set before play(); not owned.
  void set_operator(ReplayOperator* op) { operator_ = op; }

  const SentLog& sent() const { return sent_; }
  // Writes the sent log's files (sent_log_dir) and takes the emulator's last writes into sent():
  // after the last answer, before the recording is checked.
  void write_sent_log();
  // Each fault's timeline (empty without faults): when it began and ended, what it did.
  std::vector<FaultTimeline> fault_timeline() const;

 private:
  struct Devices;
  void serve_triggers();
  void on_time_server_sent(const detail::TimeServerAction& action, std::chrono::steady_clock::time_point at);
  void answer_trigger(std::uint8_t low_id, std::uint8_t lens_mask);
  // Hands the queued time-server frames and pulses to the daemon; false when the replay must stop.
  bool flush_time_server();
  // Waits until `until`, answering triggers and retrying a refused CAN frame meanwhile; false when
  // the replay must stop.
  bool wait_until(std::chrono::steady_clock::time_point until);
  bool still_going();
  void abort(const std::string& reason);
  void report_progress(bool force);
  void finish_imu_stats();
  // Sends one lidar datagram from its route's socket (or, foreign, from the fault's sender) and
  // logs it; false when the replay must stop.
  bool send_lidar(std::size_t route, std::span<const std::uint8_t> payload, bool foreign);
  // Faults due by recorded time t_s: device steps (IMU, CAN) and foreign datagrams.
  bool run_faults(double t_s);
  void do_device_action(const DueAction& a);
  void stamp_fault_edges();
  double recorded_s(HostNs host_ns) const { return static_cast<double>(host_ns - origin_host_ns_) * 1e-9; }

  ReplaySessionOptions options_;
  bundle::BundleOpenOptions open_options_;
  std::unique_ptr<bundle::BundleReader> reader_;
  std::unique_ptr<LidarRoutes> routes_;
  ImuStream imu_;
  std::unique_ptr<Devices> devices_;
  SentLog sent_;
  std::unique_ptr<FaultPlan> faults_;
  std::unique_ptr<class SentLogFiles> sent_files_;
  int foreign_fd_ = -1;
  bool can_gone_ = false;  // a can_gone fault holds: nothing crosses the bus either way
  std::vector<OutgoingDatagram> outgoing_;
  ReplaySummary summary_;
  ReplayOperator* operator_ = nullptr;
  std::chrono::steady_clock::time_point created_;
  bool imu_waited_ = false;
  std::uint64_t go_to_measurement_at_start_ = 0;
  // The camera answer's clock: the last TS_PPS sent, by its due time and recorded host time.
  bool have_pps_ = false;
  std::chrono::steady_clock::time_point pps_due_{};
  HostNs pps_host_ns_ = 0;
  HostNs last_sent_host_ns_ = 0;
  HostNs origin_host_ns_ = 0, end_host_ns_ = 0;
  std::chrono::steady_clock::time_point last_keep_going_check_{}, last_progress_{};
};

}  // namespace armap::replay
