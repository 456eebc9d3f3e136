// What the per-stream checks share: the bundle's folder, its rig, the report, and the facts one
// stream's check hands to another (the CAN pulses and PPS the IMU and capture checks need).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "armap/bundle/bundle_check.hpp"
#include "armap/bundle/manifest.hpp"
#include "armap/config/rig_config.hpp"
#include "armap/types/time.hpp"
#include "armap/io/dropped_tail.hpp"

namespace armap::bundle::check {

struct StreamCount {
  std::uint64_t bytes = 0;
  std::uint64_t records = 0;
  io::DroppedTail tail;                // what the reader dropped after the last complete record
  const char* record_name = "record";  // "line", "message": for io::describe
};

struct CheckContext {
  CheckContext(std::string bundle_dir, CheckReport& out) : dir(std::move(bundle_dir)), report(out) {}

  std::string dir;
  config::RigConfig rig;
  std::optional<Manifest> manifest;
  CheckReport& report;
  bool tails_allowed = false;  // a "recovered" or open bundle may end mid-record

  // Filled by the stream checks:
  std::map<std::string, StreamCount> streams;  // bundle-relative path -> what was read
  HostNs lidar_first_host_ns = 0, lidar_last_host_ns = 0;
  HostNs can_first_host_ns = 0, can_last_host_ns = 0;
  std::uint64_t imu_pulses_logged = 0, imu_pulse_span = 0;  // frames seen, last-first+1 (unwrapped)
  std::vector<std::pair<std::uint8_t, TstUs>> cam_fired;    // capture id, TST of the shutter
  TstUs first_pps_tst_us = 0, last_pps_tst_us = 0;
  std::uint64_t imu_messages = 0;

  std::string path(const std::string& relative) const { return dir + "/" + relative; }
};

void check_lidar_stream(CheckContext& ctx);
void check_can_stream(CheckContext& ctx);
void check_imu_stream(CheckContext& ctx);
void check_captures(CheckContext& ctx);
void check_ground_truth(CheckContext& ctx);

std::string fmt_count(std::uint64_t n);

// How a counter that should step by +1 moved (modulo 2^bits): the frames it says are missing, or
// that it repeated or went back. Counters never go back, so a large step is a backward one.
struct CounterStep {
  std::uint64_t missing = 0;  // forward gap: values skipped
  bool repeated = false;      // the same value again
  bool backwards = false;     // behind the previous one
  std::uint64_t back_by = 0;  // how far, when backwards
};
CounterStep counter_step(std::uint64_t previous, std::uint64_t current, int bits);

}  // namespace armap::bundle::check
