// The stable map as the file a mapping engineer opens (map.ply / map.pcd): each voxel's centroid,
// its surface normal and how many scans saw it. Normals come from the map's own neighbourhoods
// (core/gicp's k-nearest planes) and face the walk: flipped towards the nearest trajectory
// position, so a wall's normal points into the room it was seen from and CloudCompare's and
// Open3D's shading and Poisson meshing read the side correctly.
#pragma once

#include <span>

#include <Eigen/Core>

#include "armap/io/point_cloud.hpp"
#include "armap/stable_map/map_fusion.hpp"

namespace armap::mapping {

struct MapCloudParams {
  int normal_neighbours = 12;        // k of the plane fit; at 5 cm voxels a 10-15 cm patch
  double normal_max_distance_m = 0.3;  // fewer than k within: the point keeps a zero normal (flagged by observations)
};

struct MapCloudStats {
  std::size_t points = 0, without_normal = 0;
};

// trajectory: positions the map was seen from (every sweep's base position, or a subsample).
io::PointCloud map_cloud(std::span<const stable_map::MapPoint> map, std::span<const Eigen::Vector3d> trajectory,
                         const MapCloudParams& params = {}, MapCloudStats* stats = nullptr);

}  // namespace armap::mapping
