// Which voxels exist, one bit each, grouped in blocks of 8 x 8 x 8 voxels (64 bytes, one cache line)
// behind one hash entry per block: a free-space ray jumps over a missing block in one step instead
// of looking up each of its up to 22 voxels in the voxel index, and inside a block it tests a bit
// before paying for a lookup. Most of a ray crosses air, so this is where its time went
// (README.md: the measured cost before and after).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "armap/stable_map/voxel_index.hpp"

namespace armap::stable_map {

class OccupancyBlocks {
 public:
  static constexpr int kShift = 3;  // 8 voxels a side
  static constexpr int kSide = 1 << kShift;
  using Bits = std::array<std::uint64_t, 8>;

  static Eigen::Vector3i block_of(const Eigen::Vector3i& cell) {
    return {cell.x() >> kShift, cell.y() >> kShift, cell.z() >> kShift};  // floor division (C++20 shifts)
  }
  static bool test(const Bits& bits, const Eigen::Vector3i& cell) {
    const unsigned i = static_cast<unsigned>(cell.x() & (kSide - 1)) | (static_cast<unsigned>(cell.y() & (kSide - 1)) << 3) |
                       (static_cast<unsigned>(cell.z() & (kSide - 1)) << 6);
    return (bits[i >> 6] >> (i & 63u)) & 1u;
  }

  // Marks the voxel `cell` as existing.
  void set(const Eigen::Vector3i& cell);
  // The bits of block `block` (block_of's coordinates), or nullptr when none of its voxels exists.
  const Bits* find(const Eigen::Vector3i& block) const {
    const std::uint32_t i = index_.find(key_of(block));
    return i == kNoIndex ? nullptr : &bits_[i];
  }
  std::size_t blocks() const { return bits_.size(); }
  std::size_t bytes() const { return bits_.capacity() * sizeof(Bits) + index_.bytes(); }

 private:
  VoxelIndex index_;
  std::vector<Bits> bits_;
};

}  // namespace armap::stable_map
