// The daemon's health, as counters each stage writes and any thread reads (the DDS thread turns
// them into DaemonState; the watchdog checks the heartbeats). Every counter has one writer, so
// relaxed loads and stores suffice; a reader sees each value exact as of some recent instant.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>

#include "armap/types/time.hpp"

namespace armap::daemon {

inline void bump(std::atomic<std::uint64_t>& counter, std::uint64_t by = 1) noexcept {
  counter.store(counter.load(std::memory_order_relaxed) + by, std::memory_order_relaxed);
}
inline std::uint64_t read(const std::atomic<std::uint64_t>& counter) noexcept {
  return counter.load(std::memory_order_relaxed);
}

inline constexpr std::size_t kMaxLidars = 8;  // the rig loader's limit

struct LidarReceiveHealth {
  std::atomic<std::uint64_t> datagrams{0}, bytes{0};
  std::atomic<std::uint64_t> kernel_drops{0};      // SO_RXQ_OVFL
  std::atomic<std::uint64_t> pipeline_drops{0};    // pipeline ring full
  std::atomic<std::uint64_t> recorder_drops{0};    // recorder ring full while recording
  std::atomic<std::uint64_t> truncated{0};         // larger than a slot
  std::atomic<std::uint64_t> last_host_ns{0};
};

struct ReceiveHealth {
  std::array<LidarReceiveHealth, kMaxLidars> lidars;
  std::atomic<std::uint64_t> unknown_sender{0};  // a datagram on a rig port from no rig lidar
  std::atomic<std::uint64_t> last_unknown_ip{0};  // that sender's IPv4, network order in the low 32 bits
  std::atomic<std::uint64_t> heartbeat{0};
};

enum class ImuLinkState : int { kOpening = 0, kConfiguring = 1, kMeasuring = 2, kGone = 3 };

struct ImuHealth {
  std::atomic<int> state{static_cast<int>(ImuLinkState::kOpening)};
  std::atomic<std::uint64_t> bytes{0}, samples{0};
  std::atomic<std::uint64_t> pipeline_drops{0}, recorder_drops{0};
  std::atomic<std::uint64_t> configure_failures{0};  // attempts that ended without measurement
  std::atomic<std::uint64_t> garbage_bytes{0};       // the Xbus framer skipped them (line noise)
  std::atomic<std::uint64_t> bad_checksums{0};       // messages the framer refused for their checksum
  std::atomic<std::uint64_t> wake_ups{0};            // WakeUp from the device: it (re)booted
  std::atomic<std::uint64_t> disconnects{0};         // the serial line hung up (unplugged)
  std::atomic<std::uint64_t> last_sample_host_ns{0};
  std::atomic<std::uint64_t> heartbeat{0};
};

struct TimeServerHealth {
  std::atomic<std::uint64_t> frames{0}, pps{0}, pulses{0}, decode_errors{0};
  std::atomic<std::uint64_t> pipeline_drops{0}, recorder_drops{0};
  std::atomic<std::uint64_t> status_flags{0}, satellites{0};  // of the latest TS_STATUS
  std::atomic<std::uint64_t> last_pps_host_ns{0}, last_pulse_host_ns{0};
  std::atomic<std::uint64_t> captures_ok{0}, captures_failed{0}, stray_fired{0};
  std::atomic<std::uint64_t> transport_errors{0};
  // Frames the timeline says never came: TS_PPS whose TST skips whole seconds, TS_IMU_PULSE whose
  // sequence skips numbers (rig.md: frames can be lost; the timeline carries on over them).
  std::atomic<std::uint64_t> lost_pps{0}, lost_pulses{0};
  std::atomic<std::uint64_t> transport_reopens{0};  // the transport closed and opened again (gone, or silent)
  std::atomic<std::uint64_t> heartbeat{0};
};

// Lidar clock as the pipeline judges it from the MSOP header against the TST timeline.
enum class LidarSyncState : int { kUnknown = 0, kSynced = 1, kUnsynced = 2 };

struct PipelineHealth {
  std::atomic<std::uint64_t> sweeps{0}, degenerate{0}, degraded{0}, lost{0};
  std::array<std::atomic<std::uint64_t>, kMaxLidars> scans{};
  std::array<std::atomic<std::uint64_t>, kMaxLidars> lost_packets{};
  // The decoder's view of each lidar's datagrams (robosense::Rs16Counters): refused as damaged
  // (bad magic, tail, header), arrived twice, put back in counter order.
  std::array<std::atomic<std::uint64_t>, kMaxLidars> bad_packets{};
  std::array<std::atomic<std::uint64_t>, kMaxLidars> duplicate_packets{};
  std::array<std::atomic<std::uint64_t>, kMaxLidars> reordered_packets{};
  std::array<std::atomic<int>, kMaxLidars> lidar_sync{};
  std::array<std::atomic<std::uint64_t>, kMaxLidars> restamped_scans{};  // stamped from host time (unsynced)
  std::atomic<std::uint64_t> imu_stamped{0}, imu_unpaired{0};
  std::atomic<std::uint64_t> imu_stamp_uncertainty_ns{0};  // ImuSampleClock's bound on the latest stamp
  std::atomic<std::uint64_t> pose_drops{0}, preview_drops{0};
  std::atomic<std::uint64_t> walking_too_fast{0};  // 1 while the latest sweep was too fast to de-skew well
  std::atomic<std::uint64_t> degenerate_now{0};    // 1 while the latest sweep held directions at the prior
  std::atomic<std::uint64_t> tilted_missing{0};    // 1 while the tilted lidar is not in the sweeps
  std::atomic<std::uint64_t> tilted_uncovered{0};  // 1 while the floor around the operator is not covered by it
  std::atomic<std::uint64_t> tilted_uncovered_permille{0};  // share of that floor not covered, 0..1000
  // The host clock against TST (clock::HostTstModel, fed by the time-server pulses).
  std::atomic<std::int64_t> host_tst_drift_ppb{0};
  std::atomic<std::uint64_t> host_tst_residual_ns{0}, host_tst_resets{0}, host_tst_outliers{0};
  std::atomic<std::uint64_t> heartbeat{0};
};

enum class RecorderState : int { kIdle = 0, kRecording = 1, kStopping = 2, kError = 3 };

struct RecorderHealth {
  std::atomic<int> state{static_cast<int>(RecorderState::kIdle)};
  std::atomic<std::uint64_t> bytes{0};
  std::atomic<std::uint64_t> started_host_ns{0}, last_record_host_ns{0};
  std::atomic<std::uint64_t> free_bytes{0};
  std::atomic<std::uint64_t> backlog_permille{0};  // fullest recorder ring, 0..1000
  std::atomic<std::uint64_t> write_errors{0};
  std::atomic<std::uint64_t> last_fsync_host_ns{0};
  std::atomic<std::uint64_t> oldest_unsynced_host_ns{0};  // first write since the last fsync; 0: all on disk
  std::atomic<std::uint64_t> disk_low{0}, disk_slow{0};
  std::atomic<std::uint64_t> heartbeat{0};

  void set_bundle(const std::string& dir, const std::string& why) {
    std::lock_guard<std::mutex> lock(mutex_);
    bundle_dir_ = dir;
    last_error_ = why;
  }
  std::string bundle_dir() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return bundle_dir_;
  }
  std::string last_error() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_error_;
  }

 private:
  mutable std::mutex mutex_;  // the strings only; read by the DDS thread, written at session changes
  std::string bundle_dir_, last_error_;
};

struct DaemonHealth {
  ReceiveHealth receive;
  ImuHealth imu;
  TimeServerHealth time_server;
  PipelineHealth pipeline;
  RecorderHealth recorder;
};

}  // namespace armap::daemon
