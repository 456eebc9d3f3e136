// Submaps (paper IV-C): a few seconds of consecutive de-skewed sweeps merged into one cloud in the
// frame of their middle sweep, the unit that loop closure registers and the global optimisation
// moves. A scan's pose after the optimisation is its submap's optimised pose times the scan's pose
// in the submap, which is kept for every scan.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "armap/types/pose.hpp"
#include "armap/types/time.hpp"

namespace armap::submap {

struct Submap {
  std::size_t index = 0;                 // 0, 1, 2 ... in walk order
  std::size_t first_scan = 0;            // the input's numbering of the sweeps (add_scan's scan_index)
  std::vector<std::size_t> scans;        // every sweep in it, ascending
  std::vector<TstUs> scan_stamps_tst_us; // their stamps
  std::vector<Pose3d> T_submap_scan;     // their poses in the submap frame
  std::size_t middle = 0;                // position in `scans` of the middle sweep
  TstUs stamp_tst_us = 0;                // the middle sweep's stamp
  Pose3d T_map_submap;                   // the middle sweep's pose (from the odometry)
  double path_m = 0;                     // distance walked from the walk's first sweep to the middle one
  // The sweeps' points in the submap frame, one per voxel and lidar (the mean of that lidar's points
  // in the voxel), grouped by lidar: a place both lidars saw is one point of each, so the global
  // optimisation can tell the tilted lidar's points (whose mount it estimates) from the horizontal
  // one's (the reference) at a cost of the voxels they share.
  std::vector<Eigen::Vector3f> points;
  struct LidarRange {
    std::uint8_t lidar_id = 0;
    std::size_t begin = 0, end = 0;  // points[begin, end) came from this lidar
  };
  std::vector<LidarRange> lidars;  // ascending lidar_id, covering `points`, only lidars with points
  // Per point: the count-weighted mean position in `scans` of the sweeps whose points made it
  // (0 .. scans.size() - 1, fractional). The viewpoint it was seen from, T_submap_scan interpolated
  // there: a correction of the lidar's mount acts in that sweep's frame (core/global_opt).
  std::vector<float> point_scan;
};

}  // namespace armap::submap
