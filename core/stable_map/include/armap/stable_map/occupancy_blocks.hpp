// Which voxels exist, one bit each, grouped in blocks of 8 x 8 x 8 voxels (64 bytes, one cache line)
// behind one hash entry per block: a free-space ray jumps over a missing block in one step instead
// of looking up each of its up to 22 voxels in the voxel index, and inside a block it tests a bit
// before paying for a lookup. Most of a ray crosses air, so this is where its time went
// (README.md: the measured cost before and after).
//
// Each block also keeps the dense indices of its voxels, in bit order, so the blocks are the voxel
// index too: a lookup is one hash probe per 8^3 block (a table ~500x smaller than one per voxel,
// which mostly stays in cache) and a popcount, and a ray that already holds its block's bits pays
// only the popcount.
#pragma once

#include <array>
#include <bit>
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
  // The bit of `cell` in its block's Bits.
  static unsigned bit_of(const Eigen::Vector3i& cell) {
    return static_cast<unsigned>(cell.x() & (kSide - 1)) | (static_cast<unsigned>(cell.y() & (kSide - 1)) << 3) |
           (static_cast<unsigned>(cell.z() & (kSide - 1)) << 6);
  }
  static bool test(const Bits& bits, unsigned bit) { return (bits[bit >> 6] >> (bit & 63u)) & 1u; }
  static bool test(const Bits& bits, const Eigen::Vector3i& cell) { return test(bits, bit_of(cell)); }
  // How many bits below `bit` are set: the position of that voxel in its block's index list.
  static unsigned rank(const Bits& bits, unsigned bit) {
    unsigned r = static_cast<unsigned>(std::popcount(bits[bit >> 6] & ((std::uint64_t{1} << (bit & 63u)) - 1u)));
    for (unsigned w = 0; w < (bit >> 6); ++w) r += static_cast<unsigned>(std::popcount(bits[w]));
    return r;
  }

  // Marks the voxel `cell` as existing with dense index `voxel` (the cell must be new).
  void set(const Eigen::Vector3i& cell, std::uint32_t voxel);
  // The bits of block `block` (block_of's coordinates), or nullptr when none of its voxels exists.
  const Bits* find(const Eigen::Vector3i& block) const {
    const std::uint32_t i = index_.find(key_of(block));
    return i == kNoIndex ? nullptr : &bits_[i];
  }
  // The dense index of voxel `cell`, or kNoIndex: with `bits` = find(block_of(cell)) already in
  // hand (a ray's current block), or looked up.
  std::uint32_t voxel(const Bits& bits, const Eigen::Vector3i& cell) const {
    const unsigned bit = bit_of(cell);
    return test(bits, bit) ? voxel_of_set_bit(bits, bit) : kNoIndex;
  }
  // The same for a bit the caller has tested set (a ray walking its block).
  std::uint32_t voxel_of_set_bit(const Bits& bits, unsigned bit) const {
    return voxels_[static_cast<std::size_t>(&bits - bits_.data())][rank(bits, bit)];
  }
  std::uint32_t voxel(const Eigen::Vector3i& cell) const {
    const Bits* bits = find(block_of(cell));
    return bits == nullptr ? kNoIndex : voxel(*bits, cell);
  }
  std::size_t blocks() const { return bits_.size(); }
  std::size_t bytes() const;

 private:
  VoxelIndex index_;
  std::vector<Bits> bits_;
  std::vector<std::vector<std::uint32_t>> voxels_;  // per block, its voxels' dense indices in bit order
};

}  // namespace armap::stable_map
