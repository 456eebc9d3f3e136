// Every sweep's pose after the global optimisation (paper IV-C): its submap's optimised pose times
// the sweep's pose in the submap, which the submap kept from the odometry. The odometry's shape of
// the walk inside a submap (millimetres over 3 m) is kept; only the submaps move.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "armap/submap/submap.hpp"
#include "armap/types/pose.hpp"

namespace armap::mapping {

// T_map_submap: one optimised pose per submap (same order as `submaps`). Returns one pose per
// sweep 0 .. sweeps-1, numbered as SubmapBuilder::add_scan's scan_index; a sweep no submap holds
// keeps its odometry pose from `odometry` (size sweeps). std::invalid_argument when the sizes
// disagree or a submap names a sweep beyond `sweeps`.
std::vector<Pose3d> scan_poses_from_submaps(std::span<const submap::Submap> submaps,
                                            std::span<const Pose3d> T_map_submap, std::span<const Pose3d> odometry);

}  // namespace armap::mapping
