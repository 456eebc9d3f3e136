// A sparse voxel hash of 3-D points with bounded k-NN search, after KISS-ICP's VoxelHashMap.
//
// Why a hash and not a k-d tree: the local map changes every scan (new points in, far points out),
// and a hash inserts and crops cell by cell without ever rebuilding the structure.
// Layout (measured in the README against std::unordered_map, which spent most of a query in bucket
// division and node chasing): an open-addressing table (linear probing, power-of-two size, backward-
// shift deletion) maps a cell index to a slot in one array of fixed-capacity cells, so a cell's points
// are contiguous and a lookup is one probe in the common case. A query visits the neighbouring cells in
// order of their smallest possible distance and stops as soon as that exceeds its k-th best distance.
//
// Each point may carry the unit direction it was seen from (point -> sensor). A thin wall seen from
// both sides has two faces closer together than the point spacing; the view directions keep them
// apart: a point does not crowd out one seen from the other side, and a query with a view direction
// only meets points seen from its own half-space (README "Sides of thin walls").
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace armap::registration {

struct VoxelHashParams {
  double cell_size_m = 1.0;          // search cell edge; a query ball spans at most 5 cells per axis
  double min_point_spacing_m = 0.1;  // a point closer than this to one already in its cell is dropped
  int max_points_per_cell = 20;      // bounds memory and query cost in dense cells (<= 1000)
};

class VoxelHash {
 public:
  explicit VoxelHash(const VoxelHashParams& params = {});

  // Adds finite points (|coordinate| < kMaxAbsCoordinateM); others are ignored. Returns how many
  // were stored (the rest were too close to a stored point, in a full cell, or not usable).
  // views: empty, or one unit direction (point -> sensor) per point; a zero direction is "unknown"
  // and meets every view.
  std::size_t insert(std::span<const Eigen::Vector3f> points, std::span<const Eigen::Vector3f> views = {});
  // Drops every cell whose centre is farther than radius_m from center.
  void crop(const Eigen::Vector3d& center, double radius_m);
  void clear();

  // Up to k stored points within max_dist_m of q, nearest first (equal distances: the one met first,
  // in a fixed cell order, so the answer is deterministic). max_dist_m is clamped to 2 cell sizes and
  // k to 64. Returns the count written to out (which must hold k points).
  // With view (a unit direction q -> sensor), only points whose own view is not against it
  // (dot >= 0) are candidates; out_views, when given, receives their views (k of them).
  int nearest(const Eigen::Vector3f& q, int k, float max_dist_m, Eigen::Vector3f* out,
              const Eigen::Vector3f* view = nullptr, Eigen::Vector3f* out_views = nullptr) const;

  std::size_t point_count() const { return point_count_; }
  std::size_t cell_count() const { return live_cells_; }
  // Heap bytes held: the slot table and the cell storage (capacity, not size).
  std::size_t memory_bytes() const;
  bool empty() const { return point_count_ == 0; }
  const VoxelHashParams& params() const { return params_; }

  // Keeps every cell index far inside int32 for any allowed cell size; no local map is that large.
  static constexpr float kMaxAbsCoordinateM = 1.0e6f;

 private:
  struct Key {
    std::int32_t x, y, z;
    bool operator==(const Key&) const = default;
  };
  struct Slot {
    Key key;
    std::int32_t cell;  // index into cells_, -1: empty
  };
  struct Cell {
    Key key;
    std::int32_t count;  // points in use; -1: on the free list
  };
  struct Offset {
    std::int32_t dx, dy, dz;
    float lower_bound_m;  // smallest distance from any point of the home cell to this cell
  };

  Key key_of(const Eigen::Vector3f& p) const;
  std::size_t slot_of(const Key& k) const;
  std::int32_t find(const Key& k) const;
  std::int32_t find_or_add(const Key& k);
  void erase_slot(std::size_t slot);
  void grow_table();
  std::size_t base_of(std::int32_t cell) const { return static_cast<std::size_t>(cell) * cap_; }

  VoxelHashParams params_;
  float inv_cell_;
  float cell_f_;
  float min_spacing_sq_;
  std::size_t cap_;
  std::vector<Slot> slots_;  // power-of-two size, at most half full
  std::size_t mask_ = 0;
  std::vector<Cell> cells_;
  // Coordinates as three arrays of cells_.size() * cap_ (structure of arrays), so the distance loop
  // over a cell vectorises; measured within 3 % of xyz storage per query (the cost is in the selection
  // and the cell visits), kept because it is no slower and 4 bytes a point smaller than padded xyz.
  std::vector<float> xs_, ys_, zs_;
  std::vector<float> vxs_, vys_, vzs_;  // view directions, the same layout; zero when unknown
  std::vector<std::int32_t> free_cells_;
  std::vector<Offset> offsets_;  // neighbour cells within 2 cells, sorted by lower_bound_m
  std::size_t live_cells_ = 0;
  std::size_t point_count_ = 0;
};

}  // namespace armap::registration
