#include "armap/registration/voxel_hash.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace armap::registration {
namespace {

// Queries never ask for more neighbours than this (LOAM uses 5); it keeps the candidate list on the stack.
constexpr int kMaxNeighbours = 64;

bool usable(const Eigen::Vector3f& p) {
  return p.allFinite() && p.cwiseAbs().maxCoeff() < VoxelHash::kMaxAbsCoordinateM;
}

// Squared distance from q to the axis-aligned box [lo, lo + size] along one axis.
float axis_gap(float q, float lo, float size) {
  if (q < lo) return lo - q;
  if (q > lo + size) return q - (lo + size);
  return 0.0f;
}

}  // namespace

VoxelHash::VoxelHash(const VoxelHashParams& params) : params_(params) {
  if (!(params.cell_size_m >= 0.05 && params.cell_size_m <= 100.0)) {
    throw std::invalid_argument("VoxelHash: cell_size_m must be in [0.05, 100] m");
  }
  if (!(params.min_point_spacing_m >= 0.0 && params.min_point_spacing_m <= params.cell_size_m)) {
    throw std::invalid_argument("VoxelHash: min_point_spacing_m must be in [0, cell_size_m]");
  }
  if (params.max_points_per_cell < 1 || params.max_points_per_cell > 100000) {
    throw std::invalid_argument("VoxelHash: max_points_per_cell must be in [1, 100000]");
  }
  cell_f_ = static_cast<float>(params.cell_size_m);
  inv_cell_ = 1.0f / cell_f_;
  const auto spacing = static_cast<float>(params.min_point_spacing_m);
  min_spacing_sq_ = spacing * spacing;
}

VoxelHash::Key VoxelHash::key_of(const Eigen::Vector3f& p) const {
  return {static_cast<std::int32_t>(std::floor(p.x() * inv_cell_)),
          static_cast<std::int32_t>(std::floor(p.y() * inv_cell_)),
          static_cast<std::int32_t>(std::floor(p.z() * inv_cell_))};
}

std::size_t VoxelHash::insert(std::span<const Eigen::Vector3f> points) {
  const auto cap = static_cast<std::size_t>(params_.max_points_per_cell);
  std::size_t stored = 0;
  for (const Eigen::Vector3f& p : points) {
    if (!usable(p)) continue;
    auto& cell = cells_[key_of(p)];
    if (cell.size() >= cap) continue;
    // One point per min_point_spacing_m neighbourhood: the map keeps the first observation, so
    // re-observing a surface every scan does not grow the map (the walk's memory bound).
    const bool crowded = std::any_of(cell.begin(), cell.end(),
                                     [&](const Eigen::Vector3f& s) { return (s - p).squaredNorm() < min_spacing_sq_; });
    if (crowded) continue;
    if (cell.empty()) cell.reserve(std::min<std::size_t>(cap, 8));
    cell.push_back(p);
    ++stored;
  }
  point_count_ += stored;
  return stored;
}

void VoxelHash::crop(const Eigen::Vector3d& center, double radius_m) {
  if (!center.allFinite() || !(radius_m >= 0.0)) {
    throw std::invalid_argument("VoxelHash::crop: centre must be finite and radius >= 0");
  }
  const double half = 0.5 * params_.cell_size_m;
  const double r_sq = radius_m * radius_m;
  for (auto it = cells_.begin(); it != cells_.end();) {
    const Eigen::Vector3d c(it->first.x * params_.cell_size_m + half, it->first.y * params_.cell_size_m + half,
                            it->first.z * params_.cell_size_m + half);
    if ((c - center).squaredNorm() > r_sq) {
      point_count_ -= it->second.size();
      it = cells_.erase(it);
    } else {
      ++it;
    }
  }
}

void VoxelHash::clear() {
  cells_.clear();
  point_count_ = 0;
}

int VoxelHash::nearest(const Eigen::Vector3f& q, int k, float max_dist_m, Eigen::Vector3f* out) const {
  k = std::min(k, kMaxNeighbours);
  if (k <= 0 || cells_.empty() || !usable(q) || !(max_dist_m > 0.0f)) return 0;
  // Two cells each side at most: 125 cells, which bounds the cost of a hostile max_dist_m.
  const float radius = std::min(max_dist_m, 2.0f * cell_f_);
  std::array<float, kMaxNeighbours> best_d2;
  std::array<const Eigen::Vector3f*, kMaxNeighbours> best_p;
  int found = 0;
  float bound_d2 = radius * radius;

  auto scan_cell = [&](const Key& key) {
    const auto it = cells_.find(key);
    if (it == cells_.end()) return;
    for (const Eigen::Vector3f& s : it->second) {
      const float d2 = (s - q).squaredNorm();
      if (d2 > bound_d2) continue;
      // Insertion into the sorted list; equal distances keep the earlier point first.
      int pos = found < k ? found : k - 1;
      if (found == k && d2 >= best_d2[static_cast<std::size_t>(pos)]) continue;
      while (pos > 0 && best_d2[static_cast<std::size_t>(pos - 1)] > d2) {
        best_d2[static_cast<std::size_t>(pos)] = best_d2[static_cast<std::size_t>(pos - 1)];
        best_p[static_cast<std::size_t>(pos)] = best_p[static_cast<std::size_t>(pos - 1)];
        --pos;
      }
      best_d2[static_cast<std::size_t>(pos)] = d2;
      best_p[static_cast<std::size_t>(pos)] = &s;
      if (found < k) ++found;
      if (found == k) bound_d2 = std::min(bound_d2, best_d2[static_cast<std::size_t>(k - 1)]);
    }
  };

  const Key home = key_of(q);
  scan_cell(home);
  const Key lo = key_of(q - Eigen::Vector3f::Constant(radius));
  const Key hi = key_of(q + Eigen::Vector3f::Constant(radius));
  for (std::int32_t x = lo.x; x <= hi.x; ++x) {
    const float gx = axis_gap(q.x(), static_cast<float>(x) * cell_f_, cell_f_);
    if (gx * gx > bound_d2) continue;
    for (std::int32_t y = lo.y; y <= hi.y; ++y) {
      const float gy = axis_gap(q.y(), static_cast<float>(y) * cell_f_, cell_f_);
      if (gx * gx + gy * gy > bound_d2) continue;
      for (std::int32_t z = lo.z; z <= hi.z; ++z) {
        const Key key{x, y, z};
        if (key == home) continue;
        const float gz = axis_gap(q.z(), static_cast<float>(z) * cell_f_, cell_f_);
        if (gx * gx + gy * gy + gz * gz > bound_d2) continue;
        scan_cell(key);
      }
    }
  }
  for (int i = 0; i < found; ++i) out[i] = *best_p[static_cast<std::size_t>(i)];
  return found;
}

std::size_t VoxelHash::memory_bytes() const {
  // libstdc++ layout: one pointer per bucket, one node per cell holding the key, the vector and the cached hash.
  struct NodeModel {
    void* next;
    Key key;
    std::vector<Eigen::Vector3f> points;
    std::size_t hash;
  };
  std::size_t bytes = cells_.bucket_count() * sizeof(void*) + cells_.size() * sizeof(NodeModel);
  for (const auto& [key, points] : cells_) bytes += points.capacity() * sizeof(Eigen::Vector3f);
  return bytes;
}

}  // namespace armap::registration
