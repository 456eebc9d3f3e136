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
};
const char* to_string(GuidanceFlag flag);

// A lidar sends ~750 datagrams/s: a second without one is a cable, a power or an address
// problem (LIDAR_SILENT, and the lidar's state on the pad).
inline constexpr double kLidarSilentS = 1.0;

struct GuidanceItem {
  GuidanceFlag flag = GuidanceFlag::kDrops;
  std::string reason;
  HostNs since_host_ns = 0;
};

class GuidanceTracker {
 public:
  // The conditions that hold in `now`; `since` is kept for as long as a flag keeps holding.
  std::vector<GuidanceItem> update(const HealthSnapshot& now, const HealthSnapshot* previous,
                                   std::int64_t min_free_disk_mb);

 private:
  std::map<GuidanceFlag, HostNs> since_;
};

}  // namespace armap::daemon
