// Integer voxel keys and an open-addressing table from key to a dense index (insertion order), the
// one spatial hash of this library: no node per entry (std::unordered_map costs ~64 bytes a voxel)
// and nothing depends on iteration order of a hash, so every output is the same run to run.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace armap::stable_map {

// Cell coordinates must fit 21 bits signed: |coordinate| / cell < 2^20 (kMaxAbsCoordinateM keeps
// every accepted point well inside that at 5 mm cells and above).
inline constexpr double kMaxAbsCoordinateM = 5000.0;
inline constexpr std::uint32_t kNoIndex = 0xFFFFFFFFu;

using VoxelKey = std::uint64_t;

inline VoxelKey pack_key(std::int64_t x, std::int64_t y, std::int64_t z) {
  constexpr std::int64_t kBias = std::int64_t{1} << 20;
  constexpr std::uint64_t kMask = (std::uint64_t{1} << 21) - 1;
  return (static_cast<std::uint64_t>(x + kBias) & kMask) | ((static_cast<std::uint64_t>(y + kBias) & kMask) << 21) |
         ((static_cast<std::uint64_t>(z + kBias) & kMask) << 42);
}

inline Eigen::Vector3i cell_of(const Eigen::Vector3f& p, float inv_cell) {
  return (p * inv_cell).array().floor().cast<int>();
}

inline VoxelKey key_of(const Eigen::Vector3i& c) { return pack_key(c.x(), c.y(), c.z()); }

// True for a point the maps accept: finite and within kMaxAbsCoordinateM on every axis.
inline bool acceptable_point(const Eigen::Vector3f& p) {
  return p.allFinite() && p.cwiseAbs().maxCoeff() <= static_cast<float>(kMaxAbsCoordinateM);
}

// Key -> index, linear probing, capacity a power of two kept at most 50 % full.
class VoxelIndex {
 public:
  // The index stored for key, or kNoIndex.
  std::uint32_t find(VoxelKey key) const;
  // Stores key -> index (the key must be absent).
  void insert(VoxelKey key, std::uint32_t index);
  std::size_t size() const { return size_; }
  std::size_t bytes() const { return slots_.capacity() * sizeof(Slot); }

 private:
  struct Slot {
    VoxelKey key;
    std::uint32_t index;
  };
  static std::size_t mix(VoxelKey key);
  void grow();
  std::vector<Slot> slots_;
  std::size_t size_ = 0;
};

}  // namespace armap::stable_map
