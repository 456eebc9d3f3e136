// mounts.yaml: the lidar mounts the offline mapping estimated (T_base_lidar per lidar), written by
// armap-map and read by armap-eval against ground_truth/extrinsics.yaml. Format in
// docs/file-formats.md "mounts.yaml"; the same units and angle convention as the rig file
// (metres, degrees, R = Rz(yaw) Ry(pitch) Rx(roll)), so a line can be pasted into rig.yaml.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "armap/types/pose.hpp"

namespace armap::config {

struct MountEstimate {
  std::string id;  // the rig's lidar id ("lidar_t")
  Pose3d T_base_lidar;
  // 1-sigma uncertainty of the estimate, when the mapping has one: xyz m, roll/pitch/yaw deg.
  std::optional<std::array<double, 3>> sigma_translation_m, sigma_rpy_deg;
};

// The text of mounts.yaml (format_version 1), lidars in the given order.
std::string emit_mounts_yaml(const std::vector<MountEstimate>& mounts);

// Reads mounts.yaml. RigConfigError "FILE:LINE: KEY: ..." for a missing or unknown key, a wrong
// type, a non-finite number, a duplicate id or an unsupported format_version.
std::vector<MountEstimate> load_mounts(const std::string& path);
std::vector<MountEstimate> parse_mounts(const std::string& yaml_text, const std::string& source_name);

}  // namespace armap::config
