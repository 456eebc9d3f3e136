#include "armap/mapping/scan_poses.hpp"

#include <stdexcept>
#include <string>

namespace armap::mapping {

std::vector<Pose3d> scan_poses_from_submaps(std::span<const submap::Submap> submaps,
                                            std::span<const Pose3d> T_map_submap, std::span<const Pose3d> odometry) {
  if (T_map_submap.size() != submaps.size()) {
    throw std::invalid_argument("scan_poses_from_submaps: " + std::to_string(T_map_submap.size()) + " poses for " +
                                std::to_string(submaps.size()) + " submaps");
  }
  std::vector<Pose3d> poses(odometry.begin(), odometry.end());
  for (std::size_t k = 0; k < submaps.size(); ++k) {
    const submap::Submap& s = submaps[k];
    if (s.T_submap_scan.size() != s.scans.size()) {
      throw std::invalid_argument("scan_poses_from_submaps: submap " + std::to_string(s.index) +
                                  " has poses for " + std::to_string(s.T_submap_scan.size()) + " of its " +
                                  std::to_string(s.scans.size()) + " sweeps");
    }
    for (std::size_t i = 0; i < s.scans.size(); ++i) {
      if (s.scans[i] >= poses.size()) {
        throw std::invalid_argument("scan_poses_from_submaps: submap " + std::to_string(s.index) + " holds sweep " +
                                    std::to_string(s.scans[i]) + " of " + std::to_string(poses.size()));
      }
      poses[s.scans[i]] = T_map_submap[k] * s.T_submap_scan[i];
    }
  }
  return poses;
}

}  // namespace armap::mapping
