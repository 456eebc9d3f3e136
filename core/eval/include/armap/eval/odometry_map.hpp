// The map an odometry run implies: its de-skewed scans (ODOM_DIR/scans/NNNNNN.pcd, points in base
// at the sweep's stamp, written by OdometryOutputWriter) moved by their poses (line NNNNNN of
// ODOM_DIR/trajectory.tum, 0-based, T_map_base at that stamp). Scans that were not kept
// (OutputOptions::scan_every) are simply absent. What map_sharpness measures.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace armap::eval {

struct OdometryMap {
  std::vector<Eigen::Vector3f> points;  // map frame
  std::vector<std::size_t> scan_index;  // sweep (trajectory line) of each scan used, ascending
  std::vector<std::size_t> scan_begin;  // index into points of each scan's first point (+ end)
  std::size_t poses = 0;                // lines of trajectory.tum
};

// EvalError if trajectory.tum is missing (or only trajectory.tum.partial is there and not
// allow_partial: the run did not complete, see complete_trajectory_path), no scan exists, or a
// scan has no pose (its number is beyond the trajectory); io::IoError for a malformed file.
// Non-finite points are dropped.
OdometryMap load_odometry_map(const std::string& odom_dir, bool allow_partial = false);

}  // namespace armap::eval
