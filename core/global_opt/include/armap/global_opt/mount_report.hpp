// The mount estimate as files the operator applies: a rig-file fragment with the corrected
// T_base_lidar of the estimated lidar (rig-file schema, firmware_config/rig.yaml) and mounts.yaml
// with the estimate, its standard deviation and the correction.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "armap/global_opt/global_optimizer.hpp"

namespace armap::global_opt {

// "lidars:\n  - id: ID\n    T_base_lidar:\n      xyz: [...]\n      rpy_deg: [...]\n" with a comment
// saying where it came from: replace that lidar's T_base_lidar in the rig file with it.
std::string mount_rig_fragment(const std::string& lidar_id, const MountEstimate& mount);

// The same for several lidars (id, corrected T_base_lidar), `origin` saying in the comment what
// estimated them: replace each listed lidar's T_base_lidar in the rig file.
std::string mount_rig_fragment(const std::vector<std::pair<std::string, Pose3d>>& lidars, const std::string& origin);

// mounts.yaml: lidar id, the mount used before, the estimate, sigma (lidar axes, deg and mm), the
// base-frame correction (as armap-odom's summary.json writes it: translation_mm, rpy_deg), the
// lidar-frame delta and the number of terms; plus `imu_rotation: not_observable` and why.
std::string mounts_yaml(const std::string& lidar_id, const Pose3d& T_base_lidar_before, const MountEstimate& mount);

}  // namespace armap::global_opt
