// The odometry's sweeps for the global optimisation, streamed one at a time (a 3-minute walk's
// de-skewed sweeps are ~1.3 GB): every sweep's pose and points in base, lidar id kept, with the
// tilted lidar's points of the sweeps before the mount calibration decided moved onto the
// calibrated mount, so that one mount holds for the whole walk.
//
// Two sources: an armap-odom output folder (trajectory.tum, summary.json, sweeps.jsonl, scans/*.pcd
// whose rings 16 and above are lidar 1), or the odometry run here on the bundle, in process, which
// writes nothing to disk (the bench's default: the PCDs of one run take 2 GB).
#pragma once

#include <cstddef>
#include <functional>
#include <string>

#include "armap/types/pose.hpp"
#include "armap/types/scan.hpp"

namespace armap::global_opt::bench {

struct OdometrySweep {
  std::size_t index = 0;  // the sweep's number (trajectory line, scans/NNNNNN.pcd)
  TstUs stamp_tst_us = 0;
  Pose3d T_map_base;
  Scan points;  // base frame
};

struct MountState {
  std::string state;         // the odometry's mount calibration: calibrated, refused, skipped
  Pose3d correction;         // base frame: calibrated = correction * nominal (identity unless calibrated)
  double odometry_s = 0;     // wall time of the in-process odometry (0 for a folder)
};

using SweepSink = std::function<void(const OdometrySweep&)>;

// std::runtime_error naming the file when something is missing or malformed.
MountState read_odometry_dir(const std::string& dir, const SweepSink& sink, std::size_t tilted_lidar_id = 1);
MountState run_odometry(const std::string& bundle, bool mount_calibration, const SweepSink& sink,
                        std::size_t tilted_lidar_id = 1);

}  // namespace armap::global_opt::bench
