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
  const unsigned i = bit_of(cell);
  const unsigned word = i >> 6;
  unsigned rank = static_cast<unsigned>(std::popcount(bits[word] & ((std::uint64_t{1} << (i & 63u)) - 1u)));
  for (unsigned w = 0; w < word; ++w) rank += static_cast<unsigned>(std::popcount(bits[w]));
  bits[word] |= std::uint64_t{1} << (i & 63u);
  std::vector<std::uint32_t>& list = voxels_[b];
  list.insert(list.begin() + static_cast<std::ptrdiff_t>(rank), voxel);
}

std::size_t OccupancyBlocks::bytes() const {
  std::size_t n = bits_.capacity() * sizeof(Bits) + index_.bytes() + voxels_.capacity() * sizeof(voxels_[0]);
  for (const auto& list : voxels_) n += list.capacity() * sizeof(std::uint32_t);
  return n;
}

}  // namespace armap::stable_map
