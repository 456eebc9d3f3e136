// The local feature map of LOAM-style odometry (paper IV-B): edge and planar points in the map frame,
// kept in two voxel hashes, bounded around the operator by crop().
#pragma once

#include <cstddef>
#include <span>

#include <Eigen/Core>

#include "armap/registration/voxel_hash.hpp"

namespace armap::registration {

struct FeatureMapParams {
  // Spacing of stored points (one per neighbourhood of this size). Measured in the README on a map
  // accumulated with 1 cm noise: planar 0.2 m gave the best rotation (0.1 m: cells truncated by the cap,
  // 0.3-0.4 m: 3x the rotation error); edge spacing 0.05-0.2 m made no difference.
  double edge_voxel_m = 0.1;
  double planar_voxel_m = 0.2;
  double radius_m = 50.0;  // crop(): cells whose centre is farther than this from the operator are dropped
  // Hash cell edge: the correspondence search radius (RegistrationParams::max_correspondence_m)
  // needs at most 3 cells per axis. Measured in the README against 0.5 m and 2 m.
  double cell_size_m = 1.0;
  // Caps: a 1 m cell crossed by a wall holds ~25 points at 0.2 m spacing; an edge ~10 at 0.1 m.
  int max_edges_per_cell = 20;
  int max_planars_per_cell = 30;
};

class FeatureMap {
 public:
  explicit FeatureMap(const FeatureMapParams& params = {});

  // Points already in the map frame. Non-finite points are ignored.
  void insert_edges(std::span<const Eigen::Vector3f> points_map);
  void insert_planars(std::span<const Eigen::Vector3f> points_map);
  // Bounded memory: drop every cell farther than radius_m from center_map.
  void crop(const Eigen::Vector3d& center_map);
  void clear();

  std::size_t edge_count() const { return edges_.point_count(); }
  std::size_t planar_count() const { return planars_.point_count(); }
  std::size_t memory_bytes() const { return edges_.memory_bytes() + planars_.memory_bytes(); }
  bool empty() const { return edges_.empty() && planars_.empty(); }

  // Up to k nearest stored points within max_dist_m of q, nearest first; returns how many.
  int nearest_edges(const Eigen::Vector3f& q, int k, float max_dist_m, Eigen::Vector3f* out) const {
    return edges_.nearest(q, k, max_dist_m, out);
  }
  int nearest_planars(const Eigen::Vector3f& q, int k, float max_dist_m, Eigen::Vector3f* out) const {
    return planars_.nearest(q, k, max_dist_m, out);
  }

  const FeatureMapParams& params() const { return params_; }

 private:
  FeatureMapParams params_;
  VoxelHash edges_;
  VoxelHash planars_;
};

}  // namespace armap::registration
