// An armap-odom output folder read back for the global optimisation: every sweep's pose and
// de-skewed points (lidar id from the ring: 16 and above are lidar 1), with the tilted lidar's
// points of the sweeps before the mount calibration moved onto the calibrated mount, so that one
// mount holds for the whole walk.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "armap/types/pose.hpp"
#include "armap/types/scan.hpp"

namespace armap::global_opt::bench {

struct OdometrySweep {
  std::size_t index = 0;  // the sweep's number (trajectory line, scans/NNNNNN.pcd)
  TstUs stamp_tst_us = 0;
  Pose3d T_map_base;
  Scan points;  // base frame
};

struct OdometryRun {
  std::vector<OdometrySweep> sweeps;  // those with a scans/ file, in order
  std::string mount_state;            // summary.json's mount_calibration.state ("" without one)
  Pose3d mount_correction;            // base frame: calibrated = correction * nominal (identity if not calibrated)
  std::size_t calibrated_after = 0;   // sweeps up to this number were de-skewed on the nominal mount
  bool calibrated = false;
};

// Throws std::runtime_error naming the file when something is missing or malformed.
OdometryRun read_odometry_run(const std::string& dir, std::size_t tilted_lidar_id = 1);

}  // namespace armap::global_opt::bench
