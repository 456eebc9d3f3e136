// The 5 cm voxels the lidars' returns landed in, for ground_truth/visible_map.ply: the map
// samples in those voxels are the surface the walk saw. A sorted key list merged once per
// simulated second keeps ~10^6 voxels in a few MB, where 10^8 raw hits would take gigabytes.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace armap::sim {

inline constexpr double kVisibleVoxelM = 0.05;  // the completeness radius of armap-eval map

class HitVoxels {
 public:
  void add(const Eigen::Vector3d& world_point);
  // Sorts and merges the hits added since the last call (call it now and then to bound memory).
  void consolidate();
  // After consolidate(): whether a hit landed in the voxel of p.
  bool contains(const Eigen::Vector3f& p) const;
  std::size_t voxels() const { return sorted_.size(); }

 private:
  static std::uint64_t key(double x, double y, double z);
  std::vector<std::uint64_t> sorted_, pending_;
  // The last key seen in each of 2^16 slots: a wall is hit again by every rotation while the
  // operator passes, so most hits repeat a recent voxel and never reach pending_ (the output is
  // the same set either way; only the sorting work shrinks).
  static constexpr int kRecentBits = 16;
  std::array<std::uint64_t, std::size_t{1} << kRecentBits> recent_{};
};

}  // namespace armap::sim
