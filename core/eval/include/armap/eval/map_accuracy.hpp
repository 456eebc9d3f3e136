// How far a map is from the ground-truth surface, the paper's table I metric, and how much of the
// surface the walk could see it covers. README "Map accuracy against the ground-truth surface" gives the definitions and why.
//
//   GroundTruthSurface gt(gt_points, gt_normals);       // ground_truth/map.ply (xyz + normal)
//   MapAlignment a = align_map(gt, estimate);           // optional: ICP from the given pose
//   MapAccuracy r = evaluate_map(gt, moved(estimate, a.T_gt_est), visible);
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "armap/gicp/kd_tree.hpp"
#include "armap/types/pose.hpp"

namespace armap::eval {

enum class MapDistance {
  kPointToPlane,  // |n . (p - q)| to the nearest sample q, its normal n (README: why)
  kNearestPoint,  // |p - q|: a ground truth without normals
};
const char* to_string(MapDistance d);

// The ground-truth surface: its samples, their normals (optional) and a k-d tree over them.
class GroundTruthSurface {
 public:
  // normals: empty, or one unit vector per point. spacing_m: the sampling of the surface (the
  // simulator's --map-spacing); 0 measures it as the median nearest-neighbour distance of up to
  // 20,000 evenly strided samples. EvalError for no usable point, a normals count that differs,
  // or a negative spacing.
  GroundTruthSurface(std::vector<Eigen::Vector3f> points, std::vector<Eigen::Vector3f> normals, double spacing_m = 0);

  // The distance of p to the surface, or +inf when no sample lies within search_m of p.
  // Point-to-plane when the nearest sample is within one spacing of p's foot on its plane (p is
  // over the patch that sample stands for); otherwise p is past the edge of the surface and the
  // distance is Euclidean to that sample.
  float distance(const Eigen::Vector3f& p, float search_m) const;
  MapDistance kind() const { return normals_.empty() ? MapDistance::kNearestPoint : MapDistance::kPointToPlane; }
  double spacing_m() const { return spacing_m_; }
  const std::vector<Eigen::Vector3f>& points() const { return points_; }
  const std::vector<Eigen::Vector3f>& normals() const { return normals_; }
  const gicp::KdTree& tree() const { return tree_; }

 private:
  std::vector<Eigen::Vector3f> points_, normals_;
  gicp::KdTree tree_;
  double spacing_m_ = 0;
};

struct MapAccuracyParams {
  double ignore_above_m = 0.2;      // table I: larger errors are ignored (and counted)
  double complete_within_m = 0.05;  // a visible sample is covered by an estimated point this near
};

struct MapErrorStats {
  std::size_t points = 0;   // estimated points evaluated (finite)
  std::size_t kept = 0;     // error <= ignore_above_m
  std::size_t ignored = 0;  // points - kept
  double ignored_fraction = 0;
  double mean_m = 0, median_m = 0, rms_m = 0, p90_m = 0, max_m = 0;  // over the kept errors
};

struct MapAccuracy {
  MapDistance distance = MapDistance::kPointToPlane;
  double gt_spacing_m = 0;
  std::vector<float> error_m;  // per estimated point (+inf: no ground truth near; NaN: not finite)
  MapErrorStats stats;
  std::size_t visible_samples = 0, covered_samples = 0;
  double completeness = 0;  // covered / visible; 0 when nothing is visible
  std::vector<std::uint8_t> visible_covered;  // per visible sample: 1 covered, 0 not (or not usable)
};

// Completeness of the visible samples within `range_m` of a walk (its positions, in the same frame):
// what a map holds of the surface near the operator, apart from the far surface one ring glimpsed.
struct RangeCompleteness {
  double range_m = 0;
  std::size_t visible_samples = 0, covered_samples = 0;
  double completeness = 0;
};
std::vector<RangeCompleteness> completeness_by_range(std::span<const Eigen::Vector3f> visible,
                                                     std::span<const std::uint8_t> covered,
                                                     std::span<const Eigen::Vector3f> walk,
                                                     std::span<const double> ranges_m);

// Errors of every estimated point and completeness of `visible` (the ground-truth samples the walk
// could see; empty: completeness is not measured). EvalError for params out of range
// (ignore_above_m in (0, 10], complete_within_m in (0, 1]).
MapAccuracy evaluate_map(const GroundTruthSurface& gt, std::span<const Eigen::Vector3f> estimate,
                         std::span<const Eigen::Vector3f> visible, const MapAccuracyParams& params = {});

struct MapAlignmentParams {
  double max_correspondence_m = 0.5;  // a pair farther apart is not used (the start must be this close)
  int max_iterations = 50;
  std::size_t max_points = 200000;    // evenly strided estimate points used (speed; README)
  double converged_translation_m = 1e-5, converged_rotation_rad = 1e-6;  // a step below both stops
};

struct MapAlignment {
  Pose3d T_gt_est;  // moves the estimate onto the ground truth
  int iterations = 0;
  bool converged = false;
  std::size_t points_used = 0, correspondences = 0;  // at the last iteration
  double rms_before_m = 0, rms_after_m = 0;          // of the correspondences' distances
};

// Point-to-plane ICP (Gauss-Newton on SE(3), Huber weights at 5 cm) of the estimate onto the ground
// truth from the estimate's own pose. Needs the ground truth's normals: EvalError without them, or
// with fewer than 100 correspondences at the start (the estimate is not near the ground truth).
MapAlignment align_map(const GroundTruthSurface& gt, std::span<const Eigen::Vector3f> estimate,
                       const MapAlignmentParams& params = {});

// The points moved by T.
std::vector<Eigen::Vector3f> transform_points(std::span<const Eigen::Vector3f> points, const Pose3d& T);

}  // namespace armap::eval
