#include "armap/mapping/map_cloud.hpp"

namespace armap::mapping {

io::PointCloud map_cloud(std::span<const stable_map::MapPoint> map, const stable_map::NormalParams& params,
                         MapCloudStats* stats, const stable_map::RangeRunner& run) {
  io::PointCloud cloud;
  cloud.points.reserve(map.size());
  cloud.observations.reserve(map.size());
  for (const stable_map::MapPoint& p : map) {
    cloud.points.push_back(p.p);
    cloud.observations.push_back(p.scans);
  }
  cloud.normals = stable_map::estimate_normals(map, params, run);
  if (stats != nullptr) {
    stats->points = cloud.points.size();
    stats->without_normal = 0;
    for (const Eigen::Vector3f& n : cloud.normals) stats->without_normal += n.isZero() ? 1 : 0;
  }
  return cloud;
}

}  // namespace armap::mapping
