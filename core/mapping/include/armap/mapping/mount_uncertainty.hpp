// The global optimisation's mount estimate (core/global_opt: a correction delta in the lidar's own
// axes with its 6x6 covariance) in the rig file's terms for mounts.yaml: T_base_lidar and
// 1-sigma of its translation (base axes, m) and of its roll / pitch / yaw (deg), so that a mapping
// engineer compares it with the rig file line by line. The covariance is carried through the
// Jacobians of T_base_lidar * delta: translation t + R v, angles rpy(R exp(w)) (numerically).
#pragma once

#include <string>

#include "armap/config/mounts_file.hpp"
#include "armap/global_opt/global_optimizer.hpp"

namespace armap::mapping {

config::MountEstimate mount_in_rig_terms(const std::string& lidar_id, const global_opt::MountEstimate& estimate);

}  // namespace armap::mapping
