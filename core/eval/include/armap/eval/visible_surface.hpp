// Which ground-truth samples a walk could see, when the simulator did not write
// ground_truth/visible_map.ply (bundles from before it did): rays of every lidar are cast from the
// true trajectory into a voxelised ground-truth map, and the samples of every voxel a ray stops in
// are visible. An approximation of the simulator's own list (README "Map accuracy ...", the ray-cast row): coarser
// in time and azimuth, and people do not block rays here.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "armap/types/pose.hpp"

namespace armap::eval {

struct LidarBeams {
  Pose3d T_base_lidar;
  std::vector<double> elevation_rad;  // one per laser
  double min_range_m = 0.4, max_range_m = 150.0;
};

struct RayCastVisibilityParams {
  double voxel_m = 0.05;           // the completeness radius: a hit voxel's samples are this near the hit
  double azimuth_step_deg = 0.4;   // twice the RS-16's 0.2 deg at 600 rpm (README: measured effect)
  std::size_t max_voxels = std::size_t{1} << 31;  // the occupancy bitset's cap (256 MB); voxels grow past it
};

// T_map_base: the poses to cast from (the caller picks the rate). Returns one flag per
// ground-truth point (1 = visible). std::invalid_argument for bad params or no lidar.
std::vector<std::uint8_t> ray_cast_visible(std::span<const Eigen::Vector3f> gt_points,
                                           std::span<const Pose3d> T_map_base, std::span<const LidarBeams> lidars,
                                           const RayCastVisibilityParams& params = {});

}  // namespace armap::eval
