// A sparse voxel hash of 3-D points with bounded k-NN search, after KISS-ICP's VoxelHashMap.
//
// Why a hash and not a k-d tree: the local map changes every scan (new points in, far points out),
// and a hash inserts and crops cell by cell without ever rebuilding the structure. A query visits
// only the cells that overlap its search ball, and skips a cell as soon as the cell's box is farther
// than the current k-th best distance.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

namespace armap::registration {

struct VoxelHashParams {
  double cell_size_m = 1.0;          // search cell edge; a query ball spans at most 5 cells per axis
  double min_point_spacing_m = 0.1;  // a point closer than this to one already in its cell is dropped
  int max_points_per_cell = 20;      // bounds memory and query cost in dense cells
};

class VoxelHash {
 public:
  explicit VoxelHash(const VoxelHashParams& params = {});

  // Adds finite points (|coordinate| < kMaxAbsCoordinateM); others are ignored. Returns how many
  // were stored (the rest were too close to a stored point, in a full cell, or not finite).
  std::size_t insert(std::span<const Eigen::Vector3f> points);
  // Drops every cell whose centre is farther than radius_m from center.
  void crop(const Eigen::Vector3d& center, double radius_m);
  void clear();

  // Up to k stored points within max_dist_m of q, nearest first (equal distances: the one met first,
  // home cell first, then the others in index order, so the answer is deterministic).
  // max_dist_m is clamped to 2 cell sizes. Returns the count written to out (size >= k).
  int nearest(const Eigen::Vector3f& q, int k, float max_dist_m, Eigen::Vector3f* out) const;

  std::size_t point_count() const { return point_count_; }
  std::size_t cell_count() const { return cells_.size(); }
  // Heap bytes held: hash buckets, nodes and point storage (capacity, not size).
  std::size_t memory_bytes() const;
  bool empty() const { return point_count_ == 0; }
  const VoxelHashParams& params() const { return params_; }

  // Beyond this the int32 cell index of a 5 cm cell would overflow; no local map is that large.
  static constexpr float kMaxAbsCoordinateM = 1.0e6f;

 private:
  struct Key {
    std::int32_t x, y, z;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      // The spatial hash of Teschner et al. 2003 (the one KISS-ICP uses): three large primes.
      return static_cast<std::size_t>(static_cast<std::uint32_t>(k.x) * 73856093u ^
                                      static_cast<std::uint32_t>(k.y) * 19349669u ^
                                      static_cast<std::uint32_t>(k.z) * 83492791u);
    }
  };
  Key key_of(const Eigen::Vector3f& p) const;

  VoxelHashParams params_;
  float inv_cell_;
  float cell_f_;
  float min_spacing_sq_;
  std::unordered_map<Key, std::vector<Eigen::Vector3f>, KeyHash> cells_;
  std::size_t point_count_ = 0;
};

}  // namespace armap::registration
