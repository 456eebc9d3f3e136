#include "armap/features/surface_truth.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace armap::features {
namespace {

constexpr std::int64_t kAxisBias = 1 << 20;  // 21 bits per axis, signed voxel indices

}  // namespace

std::uint64_t SurfaceTruth::key_of(std::int64_t ix, std::int64_t iy, std::int64_t iz) const {
  return (static_cast<std::uint64_t>(ix + kAxisBias) << 42) | (static_cast<std::uint64_t>(iy + kAxisBias) << 21) |
         static_cast<std::uint64_t>(iz + kAxisBias);
}

SurfaceTruth::SurfaceTruth(const std::vector<Eigen::Vector3f>& points, const std::vector<Eigen::Vector3f>& normals,
                           const SurfaceTruthParams& params)
    : params_(params) {
  if (points.size() != normals.size()) throw std::invalid_argument("SurfaceTruth: need one normal per point");
  if (!(params.radius_m > 0.0) || !std::isfinite(params.radius_m)) {
    throw std::invalid_argument("SurfaceTruth: radius_m must be finite and > 0");
  }
  inv_voxel_ = 1.0 / params.radius_m;
  cos_edge_ = static_cast<float>(std::cos(params.edge_angle_rad));
  const std::size_t n = points.size();
  std::vector<std::uint64_t> keys(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::int64_t idx[3];
    for (int a = 0; a < 3; ++a) {
      const double v = std::floor(static_cast<double>(points[i][a]) * inv_voxel_);
      if (!(std::fabs(v) < static_cast<double>(kAxisBias - 2))) {
        throw std::invalid_argument("SurfaceTruth: point " + std::to_string(i) + " outside the voxel index range");
      }
      idx[a] = static_cast<std::int64_t>(v);
    }
    keys[i] = key_of(idx[0], idx[1], idx[2]);
  }
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t a, std::uint32_t b) { return keys[a] != keys[b] ? keys[a] < keys[b] : a < b; });
  points_.resize(n);
  normals_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    points_[i] = points[order[i]];
    normals_[i] = normals[order[i]].normalized();
  }
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j < n && keys[order[j]] == keys[order[i]]) ++j;
    cells_.emplace(keys[order[i]], std::make_pair(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)));
    i = j;
  }
}

SurfaceKind SurfaceTruth::classify(const Eigen::Vector3d& p_world) const {
  if (!p_world.allFinite()) return SurfaceKind::kNone;
  const Eigen::Vector3f p = p_world.cast<float>();
  const auto r2 = static_cast<float>(params_.radius_m * params_.radius_m);
  std::int64_t c[3];
  for (int a = 0; a < 3; ++a) {
    const double v = std::floor(p_world[a] * inv_voxel_);
    if (!(std::fabs(v) < static_cast<double>(kAxisBias - 2))) return SurfaceKind::kNone;
    c[a] = static_cast<std::int64_t>(v);
  }
  // Pass 1: any sample's normal as the seed, the sample farthest from it in angle; pass 2: the
  // sample farthest from that one. Edge if the second pass finds an angle beyond the threshold.
  const Eigen::Vector3f* seed = nullptr;
  const Eigen::Vector3f* far = nullptr;
  float far_dot = 1.0f;
  for (int pass = 0; pass < 2; ++pass) {
    float min_dot = 2.0f;
    const Eigen::Vector3f* arg = nullptr;
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(key_of(c[0] + dx, c[1] + dy, c[2] + dz));
          if (it == cells_.end()) continue;
          for (std::uint32_t i = it->second.first; i < it->second.second; ++i) {
            if ((points_[i] - p).squaredNorm() > r2) continue;
            if (!seed) seed = &normals_[i];
            const Eigen::Vector3f& ref = pass == 0 ? *seed : *far;
            const float d = std::fabs(ref.dot(normals_[i]));  // unsigned: mesh winding may flip a normal
            if (d < min_dot) {
              min_dot = d;
              arg = &normals_[i];
            }
          }
        }
      }
    }
    if (!seed) return SurfaceKind::kNone;
    far = arg;
    far_dot = min_dot;
  }
  return far_dot < cos_edge_ ? SurfaceKind::kEdge : SurfaceKind::kPlanar;
}

}  // namespace armap::features
