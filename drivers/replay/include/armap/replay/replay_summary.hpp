// What a replay sent, per stream, and how well it kept its schedule; and the record of every item
// sent that the recording check (recording_check.hpp) looks for in the daemon's bundle.
#pragma once

#include <linux/can.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "armap/replay/lateness_histogram.hpp"
#include "armap/replay/lidar_routes.hpp"
#include "armap/replay/lidar_sender.hpp"
#include "armap/replay/replay_speed.hpp"
#include "armap/xsens/emulator/mti3_emulator.hpp"

namespace armap::replay {

struct ImuReplayStats {
  bool configured = false;             // the daemon took the emulator to measurement in time
  double configured_after_s = 0;       // how long that took from the replayer's start
  std::uint64_t messages_sent = 0;     // MTData2 (and whatever else imu.xbus holds), one per pulse
  std::uint64_t bytes_sent = 0;        // what the emulator wrote for them
  std::uint64_t messages_not_sent = 0; // not configured, or the replay ended early
  std::uint64_t bytes_not_played = 0;  // after the last complete message of imu.xbus
  bool reconfigured = false;           // the daemon configured the IMU again during the replay
};

struct CanReplayStats {
  std::uint64_t frames_sent = 0;           // ts->host frames of can.log, played
  std::uint64_t host_frames_skipped = 0;   // HOST_CAM_TRIGGER in can.log: the daemon sends its own
  // TS_CAM_FIRED in can.log: they answered the recorded triggers, which are not sent; the replay
  // answers the daemon's own triggers live instead (a recorded one would reach it as a stray).
  std::uint64_t recorded_fired_skipped = 0;
  std::uint64_t captures_due = 0;          // recorded HOST_CAM_TRIGGERs handed to the operator
  std::uint64_t unusable_records = 0;      // log lines that are no classic CAN frame
  std::uint64_t send_retries = 0;          // kWouldBlock answers retried (the receiver's queue was full)
  std::uint64_t frames_received_other = 0; // frames from the daemon that are no HOST_CAM_TRIGGER
};

struct CameraReplayStats {
  std::uint64_t triggers = 0;              // HOST_CAM_TRIGGER received
  std::uint64_t answered = 0;              // TS_CAM_FIRED sent
  std::uint64_t images_staged = 0;
  std::uint64_t triggers_without_images = 0;  // the capture staged had none (no_images, no captures, v4l2 rig)
  std::uint64_t triggers_before_pps = 0;   // answered with 0 µs: no TS_PPS had been sent yet
  std::vector<std::uint32_t> capture_ids;  // the full ids reconstructed, in order
};

struct StreamLateness {
  LatenessHistogram all, lidar, imu, can;
};

struct ReplaySummary {
  std::string bundle;
  ReplaySpeed speed;
  double recorded_s = 0;  // host time from the first to the last record played
  double wall_s = 0;      // from the schedule's start to the last send
  std::vector<LidarSocketRoute> lidar_routes;
  std::vector<LidarSocketStats> lidar_sockets;  // by route
  std::uint64_t lidar_unrouted = 0;  // datagrams of no lidar the target rig has (not sent)
  ImuReplayStats imu;
  CanReplayStats can;
  CameraReplayStats camera;
  StreamLateness lateness;  // not filled at max speed (there is no schedule to be late for)
  std::vector<std::string> dropped_tails;  // BundleReader's sentences: what each stream's cut tail lost
  std::vector<std::string> warnings;
  bool aborted = false;
  std::string abort_reason;
  std::uint64_t lidar_datagrams_dropped_by_faults = 0;  // routed, not sent (loss, silence)
  std::uint64_t can_frames_dropped_by_faults = 0;       // ts->host frames lost (pps/pulse loss, can gone)
  std::uint64_t triggers_unanswered_by_faults = 0;      // no_fired, or a trigger on a gone bus
};

// Every item sent, in send order, for the recording check.
struct SentPulse {
  std::uint64_t pulse_seq = 0;  // BundleReader's unwrapped pulse number of the message's pulse
  bool paired = false;          // whether the message was paired with a pulse at all
};

struct SentLog {
  std::vector<std::uint64_t> lidar_datagrams;  // by route: datagrams sent from it (after faults)
  std::uint64_t foreign_datagrams = 0;         // lidar_foreign faults: from an address of no lidar
  std::string files_dir;                       // sent-lidar.pcap and the others (sent_log_files.hpp); empty: none
  std::vector<struct can_frame> can_frames;    // every ts->host frame: can.log's and the TS_CAM_FIRED answers
  std::vector<std::int64_t> can_sent_ns;       // CLOCK_REALTIME of each, at the send
  std::vector<SentPulse> imu_pulses;           // one per emulator pulse(): pulse k sent chunk k
  std::uint64_t imu_messages_written = 0;      // chunks the emulator wrote (== pulses unless reconfigured)
  bool imu_reconfigured = false;
  // Every write of the emulator in measurement state, as it went out (garbage and damaged
  // messages included), and when it went out.
  std::vector<xsens::emulator::MeasurementWrite> imu_writes;
  // Writes within this of an unplug, a mute or a reboot may have died in the line (the pty
  // discards what the host had not read when the master closes): not counted missing.
  std::vector<std::chrono::steady_clock::time_point> imu_line_cuts;
  bool imu_faulted = false;  // an IMU fault changed what the emulator wrote: compared write by write
};

}  // namespace armap::replay
