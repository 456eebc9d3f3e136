#include "armap/registration/feature_map.hpp"

#include <stdexcept>

namespace armap::registration {
namespace {

VoxelHashParams hash_params(const FeatureMapParams& p, FeatureKind kind) {
  if (!(p.radius_m > 0.0 && p.radius_m <= 1.0e4)) {
    throw std::invalid_argument("FeatureMap: radius_m must be in (0, 1e4] m");
  }
  VoxelHashParams h;
  h.cell_size_m = p.cell_size_m;
  h.min_point_spacing_m = kind == FeatureKind::kEdge ? p.edge_voxel_m : p.planar_voxel_m;
  h.max_points_per_cell = kind == FeatureKind::kEdge ? p.max_edges_per_cell : p.max_planars_per_cell;
  return h;
}

}  // namespace

FeatureMap::FeatureMap(const FeatureMapParams& params)
    : params_(params),
      hashes_{{VoxelHash(hash_params(params, FeatureKind::kEdge)),
               VoxelHash(hash_params(params, FeatureKind::kPlanar))}} {}

void FeatureMap::insert(FeatureKind kind, std::span<const Eigen::Vector3f> points_map) {
  hashes_[kind].insert(points_map);
}

void FeatureMap::insert(FeatureKind kind, std::span<const Eigen::Vector3f> points_map,
                        const Eigen::Vector3f& sensor_map) {
  views_.resize(points_map.size());
  for (std::size_t i = 0; i < points_map.size(); ++i) views_[i] = view_direction(sensor_map - points_map[i]);
  hashes_[kind].insert(points_map, views_);
}

void FeatureMap::crop(const Eigen::Vector3d& center_map) {
  for (auto& h : hashes_.of_kind) h.crop(center_map, params_.radius_m);
}

void FeatureMap::clear() {
  for (auto& h : hashes_.of_kind) h.clear();
}

std::size_t FeatureMap::memory_bytes() const {
  return hashes_[FeatureKind::kEdge].memory_bytes() + hashes_[FeatureKind::kPlanar].memory_bytes();
}

}  // namespace armap::registration
