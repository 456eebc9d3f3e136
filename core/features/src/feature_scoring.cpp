#include "armap/features/feature_scoring.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace armap::features {

PoseTimeline::PoseTimeline(std::vector<io::TumPose> poses) : poses_(std::move(poses)) {
  if (poses_.empty()) throw std::invalid_argument("PoseTimeline: no poses");
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    if (!std::isfinite(poses_[i].t_s)) throw std::invalid_argument("PoseTimeline: non-finite time");
    if (i > 0 && !(poses_[i].t_s > poses_[i - 1].t_s)) {
      throw std::invalid_argument("PoseTimeline: times not strictly increasing at pose " + std::to_string(i));
    }
  }
}

bool PoseTimeline::at(double t_s, Pose3d& out) const {
  if (!(t_s >= poses_.front().t_s && t_s <= poses_.back().t_s)) return false;
  const auto it =
      std::upper_bound(poses_.begin(), poses_.end(), t_s, [](double t, const io::TumPose& p) { return t < p.t_s; });
  if (it == poses_.end()) {
    out = poses_.back().pose;
    return true;
  }
  const io::TumPose& b = *it;
  const io::TumPose& a = *(it - 1);
  out = interpolate(a.pose, b.pose, (t_s - a.t_s) / (b.t_s - a.t_s));
  return true;
}

namespace {

double fraction(std::uint64_t part, std::uint64_t whole) {
  return whole ? static_cast<double>(part) / static_cast<double>(whole) : 0.0;
}

}  // namespace

double FeatureScore::false_edge_fraction() const { return fraction(edges - edges_true, edges); }
double FeatureScore::false_planar_fraction() const { return fraction(planars - planars_true, planars); }
double FeatureScore::edges_per_scan() const { return fraction(edges, scans); }
double FeatureScore::planars_per_scan() const { return fraction(planars, scans); }

void score_scan_features(const ScanFeatures& features, TstUs stamp_tst_us, const Pose3d& T_base_lidar,
                         const PoseTimeline& truth_poses, const SurfaceTruth& truth, FeatureScore& score) {
  ++score.scans;
  const auto world_kind = [&](const LidarPoint& p, SurfaceKind& kind) {
    // ns sum in integers, so the one rounding is the final conversion (TST seconds ~1.7e9).
    const std::int64_t t_ns = stamp_tst_us * 1000 + p.dt_ns;
    Pose3d T_map_base;
    if (!truth_poses.at(static_cast<double>(t_ns) * 1e-9, T_map_base)) return false;
    const Eigen::Vector3d p_lidar(static_cast<double>(p.x), static_cast<double>(p.y), static_cast<double>(p.z));
    kind = truth.classify(T_map_base * (T_base_lidar * p_lidar));
    return true;
  };
  for (const LidarPoint& p : features.edges) {
    SurfaceKind kind{};
    if (!world_kind(p, kind)) {
      ++score.no_pose;
      continue;
    }
    ++score.edges;
    if (kind == SurfaceKind::kEdge) ++score.edges_true;
    if (kind == SurfaceKind::kPlanar) ++score.edges_on_plane;
    if (kind == SurfaceKind::kNone) ++score.edges_no_surface;
  }
  for (const LidarPoint& p : features.planars) {
    SurfaceKind kind{};
    if (!world_kind(p, kind)) {
      ++score.no_pose;
      continue;
    }
    ++score.planars;
    if (kind == SurfaceKind::kPlanar) ++score.planars_true;
    if (kind == SurfaceKind::kEdge) ++score.planars_on_edge;
    if (kind == SurfaceKind::kNone) ++score.planars_no_surface;
  }
}

}  // namespace armap::features
