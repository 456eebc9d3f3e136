// The sweeps an armap-odom output folder holds, for the benches that work on a recorded odometry
// run (loop precision, submap statistics, the global optimisation): trajectory.tum gives each
// sweep's stamp and pose, scans/NNNNNN.pcd its de-skewed points in base (a sweep without its PCD,
// `--scan-every`, is skipped). Each PCD is read and handed over in walk order, one at a time: a
// 3-minute walk's scans are ~2 GB.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>

#include "armap/io/point_cloud.hpp"
#include "armap/types/pose.hpp"
#include "armap/types/scan.hpp"
#include "armap/types/time.hpp"

namespace armap::bench {

struct OdometryFolderScan {
  std::size_t index = 0;  // the trajectory line and scans/NNNNNN.pcd
  TstUs stamp_tst_us = 0;
  Pose3d T_map_base;
  const io::PointCloud* cloud = nullptr;
};

// Returns how many scans were read; std::runtime_error (naming the file) from the readers.
std::size_t for_each_odometry_scan(const std::filesystem::path& dir,
                                   const std::function<void(const OdometryFolderScan&)>& fn);

// The cloud's points as a base-frame Scan, xyz only (every point lidar 0, ring 0).
Scan xyz_scan(const io::PointCloud& cloud);

}  // namespace armap::bench
