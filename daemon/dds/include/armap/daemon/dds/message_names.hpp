// The names of armap.idl's enumerators as the pad prints them and JSON carries them: the IDL
// enumerator without its group prefix ("RECORDING", "SYNCED", "WALKING_TOO_FAST"). A value the
// IDL does not define (a newer daemon) is "UNKNOWN(<n>)", never a crash or a wrong name. They
// take the field by reference and read its number (fields.hpp enum_value), so that value is
// never loaded as the enum.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "armap.h"

namespace armap::daemon::dds {

std::string session_state_name(const armap_msg_SessionState& v);
std::string lidar_sync_name(const armap_msg_LidarSync& v);
std::string imu_state_name(const armap_msg_ImuState& v);
std::string filter_state_name(const armap_msg_FilterState& v);
std::string guidance_flag_name(const armap_msg_GuidanceFlag& v);
std::string pose_health_name(const armap_msg_PoseHealth& v);

// The flag of a name as guidance_flag_name gives it ("DISK_LOW"), nullopt for anything else.
std::optional<armap_msg_GuidanceFlag> guidance_flag_from_name(std::string_view name);

}  // namespace armap::daemon::dds
