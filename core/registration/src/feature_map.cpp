#include "armap/registration/feature_map.hpp"

#include <stdexcept>

namespace armap::registration {
namespace {

VoxelHashParams hash_params(const FeatureMapParams& p, double spacing_m, int max_points) {
  if (!(p.radius_m > 0.0 && p.radius_m <= 1.0e4)) {
    throw std::invalid_argument("FeatureMap: radius_m must be in (0, 1e4] m");
  }
  VoxelHashParams h;
  h.cell_size_m = p.cell_size_m;
  h.min_point_spacing_m = spacing_m;
  h.max_points_per_cell = max_points;
  return h;
}

}  // namespace

FeatureMap::FeatureMap(const FeatureMapParams& params)
    : params_(params),
      edges_(hash_params(params, params.edge_voxel_m, params.max_edges_per_cell)),
      planars_(hash_params(params, params.planar_voxel_m, params.max_planars_per_cell)) {}

void FeatureMap::insert_edges(std::span<const Eigen::Vector3f> points_map) { edges_.insert(points_map); }

void FeatureMap::insert_planars(std::span<const Eigen::Vector3f> points_map) { planars_.insert(points_map); }

void FeatureMap::crop(const Eigen::Vector3d& center_map) {
  edges_.crop(center_map, params_.radius_m);
  planars_.crop(center_map, params_.radius_m);
}

void FeatureMap::clear() {
  edges_.clear();
  planars_.clear();
}

}  // namespace armap::registration
