// Scores extracted features against simulator ground truth: every feature point is moved to the
// map frame with the true pose at its own firing time (T_map_base(t) * T_base_lidar * p) and
// looked up in SurfaceTruth. A false edge is an edge feature not on a true edge (on one plane, or
// with no ground-truth surface near it: a person, a stray return); a false planar is a planar
// feature on a true edge or with no surface near it.
#pragma once

#include <cstdint>
#include <vector>

#include "armap/types/pose.hpp"
#include "armap/types/time.hpp"
#include "armap/features/feature_params.hpp"
#include "armap/features/surface_truth.hpp"
#include "armap/io/tum.hpp"

namespace armap::features {

// Ground-truth trajectory (T_map_base, TST seconds), interpolated (slerp + lerp) between samples.
class PoseTimeline {
 public:
  // std::invalid_argument unless the times are finite and strictly increasing (and >= 1 pose).
  explicit PoseTimeline(std::vector<io::TumPose> poses);
  // False outside [first, last] sample time.
  bool at(double t_s, Pose3d& out) const;

 private:
  std::vector<io::TumPose> poses_;
};

struct FeatureScore {
  std::uint64_t scans = 0;
  std::uint64_t edges = 0, edges_true = 0, edges_on_plane = 0, edges_no_surface = 0;
  std::uint64_t planars = 0, planars_true = 0, planars_on_edge = 0, planars_no_surface = 0;
  std::uint64_t no_pose = 0;  // feature points outside the trajectory's time span (not scored)

  double false_edge_fraction() const;
  double false_planar_fraction() const;
  double edges_per_scan() const;
  double planars_per_scan() const;
};

// Adds one scan's features (in the lidar frame, dt_ns relative to stamp_tst_us) to `score`.
void score_scan_features(const ScanFeatures& features, TstUs stamp_tst_us, const Pose3d& T_base_lidar,
                         const PoseTimeline& truth_poses, const SurfaceTruth& truth, FeatureScore& score);

}  // namespace armap::features
