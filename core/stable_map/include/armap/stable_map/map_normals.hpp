// Surface normals of a fused map for map.ply: the smallest-eigenvalue direction of the covariance
// of the map points within radius_m of each point (at least min_neighbours of them, the point
// itself included). The map points are voxel centroids 5 cm apart, so a 10-12 cm radius sees the
// 3 x 3 to 5 x 5 patch of a surface around each. Each normal is turned toward the sensor that
// last hit its voxel (MapPoint::view), or left as the solver returns it when view is zero.
// Deterministic: the neighbours are visited in a fixed order.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "armap/stable_map/map_fusion.hpp"

namespace armap::stable_map {

struct NormalParams {
  double radius_m = 0.12;
  std::size_t min_neighbours = 5;
};

// One unit normal per map point; (0, 0, 0) where fewer than min_neighbours points are within the
// radius or they are collinear. std::invalid_argument for radius_m outside (0, 10] or
// min_neighbours < 3. run (optional): spreads ranges of points over the caller's threads.
std::vector<Eigen::Vector3f> estimate_normals(std::span<const MapPoint> map, const NormalParams& params = {},
                                              const RangeRunner& run = {});

}  // namespace armap::stable_map
