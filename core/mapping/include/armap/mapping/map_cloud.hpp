// The stable map as the file a mapping engineer opens (map.ply / map.pcd): each voxel's centroid,
// its surface normal and how many scans saw it. The normals are core/stable_map's (a plane through
// the map's own 10-15 cm neighbourhood, turned toward the sensor that last hit the voxel), so a
// wall's normal points into the room it was seen from and CloudCompare's and Open3D's shading and
// Poisson meshing read the side correctly.
#pragma once

#include <span>

#include "armap/io/point_cloud.hpp"
#include "armap/stable_map/map_fusion.hpp"
#include "armap/stable_map/map_normals.hpp"

namespace armap::mapping {

struct MapCloudStats {
  std::size_t points = 0, without_normal = 0;  // without: too few neighbours; written as (0, 0, 0)
};

// run (optional): the normals' work on the caller's threads (stable_map::estimate_normals).
io::PointCloud map_cloud(std::span<const stable_map::MapPoint> map, const stable_map::NormalParams& params = {},
                         MapCloudStats* stats = nullptr, const stable_map::RangeRunner& run = {});

}  // namespace armap::mapping
