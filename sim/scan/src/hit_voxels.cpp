#include "hit_voxels.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace armap::sim {

std::uint64_t HitVoxels::key(double x, double y, double z) {
  // 21 bits per axis: +-52 km at 5 cm, far beyond any scene.
  const auto axis = [](double v) {
    return static_cast<std::uint64_t>(std::floor(v / kVisibleVoxelM) + (1 << 20)) & 0x1FFFFF;
  };
  return axis(x) << 42 | axis(y) << 21 | axis(z);
}

void HitVoxels::add(const Eigen::Vector3d& p) {
  // Keys are never 0 (each axis is offset by 2^20), so the zeroed slots match nothing.
  const std::uint64_t k = key(p.x(), p.y(), p.z());
  std::uint64_t& slot = recent_[(k * 0x9E3779B97F4A7C15ULL) >> (64 - kRecentBits)];
  if (slot == k) return;
  slot = k;
  pending_.push_back(k);
}

void HitVoxels::consolidate() {
  std::sort(pending_.begin(), pending_.end());
  pending_.erase(std::unique(pending_.begin(), pending_.end()), pending_.end());
  std::vector<std::uint64_t> merged;
  merged.reserve(sorted_.size() + pending_.size());
  std::set_union(sorted_.begin(), sorted_.end(), pending_.begin(), pending_.end(), std::back_inserter(merged));
  sorted_.swap(merged);
  pending_.clear();
}

bool HitVoxels::contains(const Eigen::Vector3f& p) const {
  return std::binary_search(sorted_.begin(), sorted_.end(), key(p.x(), p.y(), p.z()));
}

}  // namespace armap::sim
