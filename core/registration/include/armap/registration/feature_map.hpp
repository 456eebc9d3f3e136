// The local feature map of LOAM-style odometry (paper IV-B): edge and planar points in the map frame,
// one voxel hash per feature kind, bounded around the operator by crop().
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "armap/types/feature_kind.hpp"
#include "armap/registration/voxel_hash.hpp"

namespace armap::registration {

// The view direction of a point seen along `to_sensor` (point -> sensor): the unit vector, or zero
// (unknown, meets every view) for a point at the sensor.
inline Eigen::Vector3f view_direction(const Eigen::Vector3f& to_sensor) {
  const float n = to_sensor.norm();
  return n > 0.0f ? Eigen::Vector3f(to_sensor / n) : Eigen::Vector3f::Zero();
}

struct FeatureMapParams {
  double edge_voxel_m = 0.1;    // spacing of stored edge points (README: "Map spacing")
  double planar_voxel_m = 0.2;  // spacing of stored planar points (README: "Map spacing")
  double radius_m = 50.0;       // crop(): cells farther than this from the operator are dropped
  double cell_size_m = 1.0;     // hash cell edge; >= the correspondence radius / 2 (README)
  int max_edges_per_cell = 20;  // caps: a 1 m cell crossed by a wall holds ~25 points at 0.2 m
  int max_planars_per_cell = 30;
};

class FeatureMap {
 public:
  explicit FeatureMap(const FeatureMapParams& params = {});

  // Points already in the map frame. Non-finite points are ignored. Without a sensor position the
  // points carry no view direction (they meet queries from either side).
  void insert(FeatureKind kind, std::span<const Eigen::Vector3f> points_map);
  // Points seen from sensor_map (map frame): each keeps its direction toward it, so the two faces of
  // a thin wall stay two surfaces (VoxelHash).
  void insert(FeatureKind kind, std::span<const Eigen::Vector3f> points_map, const Eigen::Vector3f& sensor_map);
  // Bounded memory: drop every cell farther than radius_m from center_map.
  void crop(const Eigen::Vector3d& center_map);
  void clear();

  std::size_t count(FeatureKind kind) const { return hashes_[kind].point_count(); }
  std::size_t memory_bytes() const;
  bool empty() const { return hashes_[FeatureKind::kEdge].empty() && hashes_[FeatureKind::kPlanar].empty(); }

  // Up to k nearest stored points of `kind` within max_dist_m of q, nearest first; returns how many.
  // With view (unit, q -> sensor): only points seen from its side, their views into out_views.
  int nearest(FeatureKind kind, const Eigen::Vector3f& q, int k, float max_dist_m, Eigen::Vector3f* out,
              const Eigen::Vector3f* view = nullptr, Eigen::Vector3f* out_views = nullptr) const {
    return hashes_[kind].nearest(q, k, max_dist_m, out, view, out_views);
  }

  const FeatureMapParams& params() const { return params_; }

 private:
  FeatureMapParams params_;
  PerFeatureKind<VoxelHash> hashes_;
  std::vector<Eigen::Vector3f> views_;  // insert()'s scratch
};

}  // namespace armap::registration
