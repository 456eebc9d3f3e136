#include "armap/gicp/voxel_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <tuple>

#include "armap/gicp/kd_tree.hpp"

namespace armap::gicp {
namespace {

struct Key {
  std::int32_t x, y, z;
  bool operator==(const Key&) const = default;
  bool operator<(const Key& o) const { return std::tie(x, y, z) < std::tie(o.x, o.y, o.z); }
};

struct Voxel {
  Key key;
  std::int32_t count = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
};

// Open addressing with linear probing (power-of-two table, at most half full): the input is
// 10^5-10^6 points into 10^4-10^5 voxels, where std::unordered_map spends its time in allocation.
class VoxelTable {
 public:
  explicit VoxelTable(std::size_t expected) {
    std::size_t size = 1024;
    while (size < 2 * expected) size *= 2;
    slots_.assign(size, -1);
  }
  Voxel& at(const Key& k) {
    if (2 * (voxels_.size() + 1) > slots_.size()) grow();
    std::size_t s = slot_of(k);
    while (slots_[s] >= 0) {
      Voxel& v = voxels_[static_cast<std::size_t>(slots_[s])];
      if (v.key == k) return v;
      s = (s + 1) & (slots_.size() - 1);
    }
    slots_[s] = static_cast<std::int32_t>(voxels_.size());
    return voxels_.emplace_back(Voxel{k});
  }
  const std::vector<Voxel>& voxels() const { return voxels_; }

 private:
  std::size_t slot_of(const Key& k) const {
    const auto h = static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.x)) * 0x9E3779B97F4A7C15ull ^
                   static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.y)) * 0xC2B2AE3D27D4EB4Full ^
                   static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.z)) * 0x165667B19E3779F9ull;
    return static_cast<std::size_t>(h ^ (h >> 29)) & (slots_.size() - 1);
  }
  void grow() {
    slots_.assign(slots_.size() * 2, -1);
    for (std::size_t i = 0; i < voxels_.size(); ++i) {
      std::size_t s = slot_of(voxels_[i].key);
      while (slots_[s] >= 0) s = (s + 1) & (slots_.size() - 1);
      slots_[s] = static_cast<std::int32_t>(i);
    }
  }
  std::vector<std::int32_t> slots_;
  std::vector<Voxel> voxels_;
};

}  // namespace

std::vector<Eigen::Vector3f> voxel_downsample(std::span<const Eigen::Vector3f> points, double voxel_size_m) {
  if (!(voxel_size_m >= 1e-3 && voxel_size_m <= 100.0)) {
    throw std::invalid_argument("voxel_downsample: voxel_size_m in [0.001, 100]");
  }
  // |coordinate| < 1e6 m and voxels >= 1 mm keep every index below 1e9 < 2^31.
  const double inv = 1.0 / voxel_size_m;
  VoxelTable table(points.size() / 4);
  for (const Eigen::Vector3f& p : points) {
    if (!usable_point(p)) continue;
    const Eigen::Vector3d pd = p.cast<double>();
    const Key k{static_cast<std::int32_t>(std::floor(pd.x() * inv)), static_cast<std::int32_t>(std::floor(pd.y() * inv)),
                static_cast<std::int32_t>(std::floor(pd.z() * inv))};
    Voxel& v = table.at(k);
    v.sum += pd;
    ++v.count;
  }
  const std::vector<Voxel>& voxels = table.voxels();
  std::vector<std::int32_t> order(voxels.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::int32_t>(i);
  std::sort(order.begin(), order.end(), [&](std::int32_t a, std::int32_t b) {
    return voxels[static_cast<std::size_t>(a)].key < voxels[static_cast<std::size_t>(b)].key;
  });
  std::vector<Eigen::Vector3f> out;
  out.reserve(order.size());
  for (const std::int32_t i : order) {
    const Voxel& v = voxels[static_cast<std::size_t>(i)];
    out.push_back((v.sum / static_cast<double>(v.count)).cast<float>());
  }
  return out;
}

}  // namespace armap::gicp
