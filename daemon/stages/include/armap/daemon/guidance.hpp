// What the operator is told on the pad: each condition that holds now, with its reason and
// since when. Rules over a HealthSnapshot (the previous one for "grew since"), pure; the
// thresholds are the field's, explained beside each rule in guidance.cpp.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "armap/daemon/health_snapshot.hpp"

namespace armap::daemon {

enum class GuidanceFlag : std::uint8_t {
  kWalkingTooFast,
  kLidarSilent,
  kLidarUnsynced,
  kImuGone,
  kDegenerateStretch,
  kNotCoveredByTilted,
  kDiskLow,
  kDiskTooSlow,
  kDrops,
  kTimeServerSilent,
  kLidarPackets,     // lost, damaged, duplicated, reordered or foreign datagrams lately
  kImuLineErrors,    // line noise, bad checksums, a reboot of the IMU lately
  kTimeFramesLost,   // PPS or pulse frames lost lately, or a PPS overdue
  kCaptureFailed,    // the latest capture failed (a lens, a timeout), lately
};
const char* to_string(GuidanceFlag flag);

// A lidar sends ~750 datagrams/s: a second without one is a cable, a power or an address
// problem (LIDAR_SILENT, and the lidar's state on the pad).
inline constexpr double kLidarSilentS = 1.0;
// Counters that grow on a fault (lost datagrams, line noise, lost frames) raise their flag at once
// and hold it this long after they last grew: long enough for the operator to read it, short
// enough that it clears soon after the fault ends.
inline constexpr double kRecentS = 2.0;
// A failed capture stays on the pad this long (or until a capture succeeds).
inline constexpr double kCaptureFailureShownS = 10.0;

struct GuidanceItem {
  GuidanceFlag flag = GuidanceFlag::kDrops;
  std::string reason;
  HostNs since_host_ns = 0;
};

// Fault counters of a snapshot, and how much they grew over the last kRecentS (the oldest sample
// kept that is at least that old is the baseline; samples are kept ~every 100 ms).
struct FaultCounters {
  std::vector<std::uint64_t> lost, bad, duplicate, reordered;  // per lidar
  std::uint64_t foreign = 0;
  std::uint64_t imu_garbage = 0, imu_bad_checksums = 0, imu_wake_ups = 0;
  std::uint64_t lost_pps = 0, lost_pulses = 0;
};

class RecentGrowth {
 public:
  // Growth of every counter over the last `window_s` as of `now` (the difference to the baseline).
  FaultCounters update(HostNs now, const FaultCounters& counters, double window_s);

 private:
  std::vector<std::pair<HostNs, FaultCounters>> samples_;  // oldest first
};

class GuidanceTracker {
 public:
  // The conditions that hold in `now`; `since` is kept for as long as a flag keeps holding.
  std::vector<GuidanceItem> update(const HealthSnapshot& now, const HealthSnapshot* previous,
                                   std::int64_t min_free_disk_mb);

 private:
  std::map<GuidanceFlag, HostNs> since_;
  RecentGrowth recent_;
};

}  // namespace armap::daemon
