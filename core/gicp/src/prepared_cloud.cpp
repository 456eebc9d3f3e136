#include "armap/gicp/prepared_cloud.hpp"

#include <stdexcept>

#include "armap/gicp/voxel_grid.hpp"

namespace armap::gicp {
namespace {

// The lists renumbered to the kept points, dropped points removed. Each radius stays: every kept
// point nearer than it is still in the list.
NeighbourGraph kept_graph(const NeighbourLists& lists, const std::vector<std::int32_t>& kept_index, std::size_t kept) {
  const auto k = static_cast<std::size_t>(lists.k);
  std::vector<std::int32_t> index(kept * k, -1);
  std::vector<float> radius_sq(kept, 0.0f);
  for (std::size_t i = 0; i < kept_index.size(); ++i) {
    const std::int32_t ni = kept_index[i];
    if (ni < 0) continue;
    const auto row = static_cast<std::size_t>(ni) * k;
    std::size_t m = 0;
    for (std::size_t a = 0; a < k; ++a) {
      const std::int32_t old = lists.index[i * k + a];
      if (old >= 0 && kept_index[static_cast<std::size_t>(old)] >= 0) index[row + m++] = kept_index[static_cast<std::size_t>(old)];
    }
    radius_sq[static_cast<std::size_t>(ni)] = lists.radius_sq[i];
  }
  return NeighbourGraph(lists.k, std::move(index), std::move(radius_sq));
}

}  // namespace

PreparedCloud preprocess(std::span<const Eigen::Vector3f> points, const PreprocessParams& params) {
  validate(params.covariance);
  if (params.voxel_size_m != 0.0 && !(params.voxel_size_m >= 1e-3 && params.voxel_size_m <= 100.0)) {
    throw std::invalid_argument("preprocess: voxel_size_m 0 or in [0.001, 100]");
  }
  if (params.leaf_size < 1 || params.leaf_size > 255) throw std::invalid_argument("preprocess: leaf_size in [1, 255]");
  if (params.graph_neighbours < 0 || params.graph_neighbours > KdTree::kMaxK) {
    throw std::invalid_argument("preprocess: graph_neighbours in [0, 64]");
  }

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
  NeighbourLists lists;
  lists.k = params.graph_neighbours;
  estimate_normals(tree, voxels, params.covariance, normals, valid, &lists);
  std::vector<std::int32_t> kept_index(voxels.size(), -1);
  for (std::size_t i = 0; i < voxels.size(); ++i) {
    if (!valid[i]) continue;
    kept_index[i] = static_cast<std::int32_t>(cloud.points.size());
    cloud.points.push_back(voxels[i]);
    cloud.normals.push_back(normals[i]);
  }
  cloud.counts.without_normal = voxels.size() - cloud.points.size();
  // The tree must index exactly the kept points; rebuilt only when some were dropped.
  cloud.tree = cloud.counts.without_normal == 0 ? std::move(tree) : KdTree(cloud.points, params.leaf_size);
  cloud.graph = kept_graph(lists, kept_index, cloud.points.size());
  return cloud;
}

}  // namespace armap::gicp
