#include "armap/gicp/prepared_cloud.hpp"

#include <stdexcept>

#include "armap/gicp/voxel_grid.hpp"

namespace armap::gicp {

PreparedCloud preprocess(std::span<const Eigen::Vector3f> points, const PreprocessParams& params) {
  validate(params.covariance);
  if (params.voxel_size_m != 0.0 && !(params.voxel_size_m >= 1e-3 && params.voxel_size_m <= 100.0)) {
    throw std::invalid_argument("preprocess: voxel_size_m 0 or in [0.001, 100]");
  }
  if (params.leaf_size < 1 || params.leaf_size > 255) throw std::invalid_argument("preprocess: leaf_size in [1, 255]");

  PreparedCloud cloud;
  cloud.plane_epsilon = params.covariance.plane_epsilon;
  cloud.counts.input = points.size();
  for (const auto& p : points) cloud.counts.usable += usable_point(p) ? 1 : 0;
  std::vector<Eigen::Vector3f> voxels;
  if (params.voxel_size_m > 0.0) {
    voxels = voxel_downsample(points, params.voxel_size_m);
  } else {
    voxels.reserve(cloud.counts.usable);
    for (const auto& p : points)
      if (usable_point(p)) voxels.push_back(p);
  }
  cloud.counts.voxels = voxels.size();

  KdTree tree(voxels, params.leaf_size);
  std::vector<Eigen::Vector3f> normals;
  std::vector<std::uint8_t> valid;
  estimate_normals(tree, voxels, params.covariance, normals, valid);
  for (std::size_t i = 0; i < voxels.size(); ++i) {
    if (!valid[i]) continue;
    cloud.points.push_back(voxels[i]);
    cloud.normals.push_back(normals[i]);
  }
  cloud.counts.without_normal = voxels.size() - cloud.points.size();
  // The tree must index exactly the kept points; rebuilt only when some were dropped.
  cloud.tree = cloud.counts.without_normal == 0 ? std::move(tree) : KdTree(cloud.points, params.leaf_size);
  return cloud;
}

}  // namespace armap::gicp
