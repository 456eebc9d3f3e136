#include "armap/stable_map/occupancy_blocks.hpp"

namespace armap::stable_map {

void OccupancyBlocks::set(const Eigen::Vector3i& cell, std::uint32_t voxel) {
  const VoxelKey key = key_of(block_of(cell));
  std::uint32_t b = index_.find(key);
  if (b == kNoIndex) {
    b = static_cast<std::uint32_t>(bits_.size());
    bits_.push_back(Bits{});
    voxels_.emplace_back();
    index_.insert(key, b);
  }
  Bits& bits = bits_[b];
  const unsigned bit = bit_of(cell);
  std::vector<std::uint32_t>& list = voxels_[b];
  list.insert(list.begin() + static_cast<std::ptrdiff_t>(rank(bits, bit)), voxel);
  bits[bit >> 6] |= std::uint64_t{1} << (bit & 63u);
}

std::size_t OccupancyBlocks::bytes() const {
  std::size_t n = bits_.capacity() * sizeof(Bits) + index_.bytes() + voxels_.capacity() * sizeof(voxels_[0]);
  for (const auto& list : voxels_) n += list.capacity() * sizeof(std::uint32_t);
  return n;
}

}  // namespace armap::stable_map
