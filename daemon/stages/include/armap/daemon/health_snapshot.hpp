// The daemon's health at one instant, as plain values with rates: what the DDS thread publishes
// and what the guidance rules look at. Built from DaemonHealth's counters and the previous
// snapshot (rates are differences over the time between the two).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "armap/config/rig_config.hpp"
#include "armap/daemon/daemon_health.hpp"

namespace armap::daemon {

struct LidarSnapshot {
  std::string id;
  std::uint64_t datagrams = 0, lost_packets = 0, scans = 0;
  std::uint64_t bad_packets = 0, duplicate_packets = 0, reordered_packets = 0;
  std::uint64_t kernel_drops = 0, pipeline_drops = 0, recorder_drops = 0;
  double packets_per_s = 0;
  double silent_s = -1;  // since the last datagram; -1: none yet
  LidarSyncState sync = LidarSyncState::kUnknown;
};

struct HealthSnapshot {
  HostNs host_ns = 0;
  double uptime_s = 0;
  std::vector<LidarSnapshot> lidars;
  std::uint64_t unknown_sender = 0;
  std::string unknown_sender_ip;  // the latest one's address, dotted
  // IMU
  ImuLinkState imu_state = ImuLinkState::kOpening;
  double imu_samples_per_s = 0;
  double imu_silent_s = -1;
  std::uint64_t imu_drops = 0, imu_configure_failures = 0, imu_garbage_bytes = 0;
  std::uint64_t imu_bad_checksums = 0, imu_wake_ups = 0, imu_disconnects = 0;
  double imu_stamp_uncertainty_us = 0;
  // time server
  bool pps_seen = false, holdover = false, gnss_locked = false, camera_ready = false;
  int satellites = 0;
  double pulses_per_s = 0;
  double pps_silent_s = -1;
  std::uint64_t can_drops = 0, can_decode_errors = 0, can_transport_errors = 0;
  std::uint64_t captures_ok = 0, captures_failed = 0;
  std::uint64_t lost_pps = 0, lost_pulses = 0;
  // Set by the DDS stage, which sees each capture's outcome: the latest failure and its age.
  std::string capture_failure;
  double capture_failure_age_s = -1;
  // odometry
  std::uint64_t sweeps = 0, degenerate = 0, degraded = 0, lost = 0;
  bool degenerate_now = false, walking_too_fast = false, tilted_missing = false;
  bool tilted_uncovered = false;
  double tilted_uncovered_share = 0;  // of the floor within 1.5 m of the operator (odometry/tilted_coverage.hpp)
  std::uint64_t imu_stamped = 0, imu_unpaired = 0;
  // recorder
  RecorderState recorder = RecorderState::kIdle;
  std::string bundle_dir, recorder_error;
  std::uint64_t recording_bytes = 0, free_bytes = 0, write_errors = 0;
  double recording_s = 0, backlog_fraction = 0;
  double fsync_lag_ms = 0;  // age of the oldest recorded byte not yet fsynced; 0 when all are on disk
  bool disk_low = false, disk_slow = false;
  std::uint64_t total_drops = 0;  // every drop counter of every stage summed

  // Raw counts kept for the next snapshot's rates.
  std::uint64_t imu_samples_raw_ = 0, pulses_raw_ = 0;
};

HealthSnapshot take_snapshot(const DaemonHealth& health, const config::RigConfig& rig, HostNs now_ns,
                             HostNs started_ns, const HealthSnapshot* previous);

}  // namespace armap::daemon
