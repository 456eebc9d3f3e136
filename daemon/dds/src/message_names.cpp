#include "armap/daemon/dds/message_names.hpp"

#include <array>
#include <utility>

#include "armap/daemon/dds/fields.hpp"

namespace armap::daemon::dds {

namespace {

// names[v] for a field of an enum whose enumerators are 0..N-1 (IDL enums are).
template <class E, std::size_t N>
std::string name_of(const E& field, const std::array<const char*, N>& names) {
  const std::uint32_t i = enum_value(field);
  if (i < N) return names[i];
  return "UNKNOWN(" + std::to_string(i) + ")";
}

constexpr std::array<const char*, 14> kGuidanceNames = {
    "WALKING_TOO_FAST", "LIDAR_SILENT", "LIDAR_UNSYNCED",  "IMU_GONE", "DEGENERATE_STRETCH",
    "NOT_COVERED_BY_TILTED", "DISK_LOW", "DISK_TOO_SLOW", "DROPS", "TIME_SERVER_SILENT",
    "LIDAR_PACKETS", "IMU_LINE_ERRORS", "TIME_FRAMES_LOST", "CAPTURE_FAILED"};
static_assert(armap_msg_GUIDANCE_CAPTURE_FAILED == kGuidanceNames.size() - 1, "a guidance flag without a name");

}  // namespace

std::string session_state_name(const armap_msg_SessionState& v) {
  static_assert(armap_msg_SESSION_ERROR == 3);
  return name_of(v, std::array{"IDLE", "RECORDING", "STOPPING", "ERROR"});
}

std::string lidar_sync_name(const armap_msg_LidarSync& v) {
  static_assert(armap_msg_LIDAR_SILENT == 3);
  return name_of(v, std::array{"SYNCED", "UNSYNCED", "UNKNOWN", "SILENT"});
}

std::string imu_state_name(const armap_msg_ImuState& v) {
  static_assert(armap_msg_IMU_RETRYING == 3);
  return name_of(v, std::array{"CONFIGURING", "MEASURING", "GONE", "RETRYING"});
}

std::string filter_state_name(const armap_msg_FilterState& v) {
  static_assert(armap_msg_FILTER_LOST == 3);
  return name_of(v, std::array{"INITIALISING", "TRACKING", "DEGRADED", "LOST"});
}

std::string guidance_flag_name(const armap_msg_GuidanceFlag& v) { return name_of(v, kGuidanceNames); }

std::string pose_health_name(const armap_msg_PoseHealth& v) {
  static_assert(armap_msg_POSE_LOST == 3);
  return name_of(v, std::array{"OK", "DEGENERATE", "PRIOR_ONLY", "LOST"});
}

std::optional<armap_msg_GuidanceFlag> guidance_flag_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kGuidanceNames.size(); ++i) {
    if (name == kGuidanceNames[i]) return static_cast<armap_msg_GuidanceFlag>(i);
  }
  return std::nullopt;
}

}  // namespace armap::daemon::dds
