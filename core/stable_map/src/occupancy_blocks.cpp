#include "armap/stable_map/occupancy_blocks.hpp"

namespace armap::stable_map {

void OccupancyBlocks::set(const Eigen::Vector3i& cell) {
  const VoxelKey key = key_of(block_of(cell));
  std::uint32_t b = index_.find(key);
  if (b == kNoIndex) {
    b = static_cast<std::uint32_t>(bits_.size());
    bits_.push_back(Bits{});
    index_.insert(key, b);
  }
  const unsigned i = static_cast<unsigned>(cell.x() & (kSide - 1)) | (static_cast<unsigned>(cell.y() & (kSide - 1)) << 3) |
                     (static_cast<unsigned>(cell.z() & (kSide - 1)) << 6);
  bits_[b][i >> 6] |= std::uint64_t{1} << (i & 63u);
}

}  // namespace armap::stable_map
