#include "armap/mapping/map_cloud.hpp"

#include <limits>
#include <vector>

#include "armap/gicp/covariance.hpp"
#include "armap/gicp/kd_tree.hpp"

namespace armap::mapping {

io::PointCloud map_cloud(std::span<const stable_map::MapPoint> map, std::span<const Eigen::Vector3d> trajectory,
                         const MapCloudParams& params, MapCloudStats* stats) {
  io::PointCloud cloud;
  cloud.points.reserve(map.size());
  cloud.observations.reserve(map.size());
  for (const stable_map::MapPoint& p : map) {
    cloud.points.push_back(p.p);
    cloud.observations.push_back(p.scans);
  }
  const gicp::KdTree tree(cloud.points);
  gicp::CovarianceParams cov;
  cov.neighbours = params.normal_neighbours;
  cov.max_neighbour_distance_m = params.normal_max_distance_m;
  std::vector<std::uint8_t> valid;
  gicp::estimate_normals(tree, cloud.points, cov, cloud.normals, valid);
  std::vector<Eigen::Vector3f> path;
  path.reserve(trajectory.size());
  for (const Eigen::Vector3d& t : trajectory) path.push_back(t.cast<float>());
  const gicp::KdTree path_tree(path);
  std::size_t without = 0;
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    if (valid[i] == 0) {
      cloud.normals[i] = Eigen::Vector3f::Zero();
      ++without;
      continue;
    }
    const gicp::Neighbour nearest = path_tree.nearest(cloud.points[i], std::numeric_limits<float>::max());
    if (nearest.index >= 0 && cloud.normals[i].dot(path[static_cast<std::size_t>(nearest.index)] - cloud.points[i]) < 0) {
      cloud.normals[i] = -cloud.normals[i];
    }
  }
  if (stats != nullptr) *stats = {cloud.points.size(), without};
  return cloud;
}

}  // namespace armap::mapping
