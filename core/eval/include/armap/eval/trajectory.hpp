// Timestamped poses and estimate/reference pairs, the input of every trajectory metric here.
// Poses are T_map_base (pose.hpp convention); t_s is seconds in one time base shared by both
// trajectories (TST seconds for the simulator's ground truth and the odometry output).
#pragma once

#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "armap/types/pose.hpp"

namespace armap::eval {

// Every failure of this library (too few pairs, degenerate geometry, unsorted times) is an
// EvalError saying what was wrong with which input, so a metric is never silently NaN.
class EvalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct StampedPose {
  double t_s = 0;
  Pose3d pose;
};

struct PosePair {
  double t_s;
  Pose3d est, ref;
};

// Sum of the distances between consecutive positions, metres.
double path_length_m(std::span<const StampedPose> poses);

// Cumulative reference path length at every pair (first = 0), the x axis of KITTI drift.
std::vector<double> reference_distance_m(std::span<const PosePair> pairs);

// Reads a TUM trajectory with armap_io's reader (its IoError "file:line: ..." for malformed or
// non-finite lines passes through) and checks what the metrics rely on: at least one pose and
// strictly increasing times (EvalError "file: pose N at t=... is not later than pose N-1").
std::vector<StampedPose> load_tum_trajectory(const std::string& path);

// A trajectory the odometry may not have finished: its output writer names the file
// trajectory.tum.partial until the run completes and renames it last (odometry_output.hpp).
// Returns `path`; EvalError when it is a ".partial" file, or when it is missing and its
// ".partial" sibling exists, saying the run did not complete and how many poses it wrote, unless
// allow_partial (then the partial file's path is returned). A missing file without a partial
// sibling is an EvalError "no such file".
std::string complete_trajectory_path(const std::string& path, bool allow_partial = false);

}  // namespace armap::eval
