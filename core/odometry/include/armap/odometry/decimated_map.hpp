// The map a run saw, to look at (armap-odom's map.ply): the de-skewed sweeps moved into the map
// frame by their poses and thinned by a voxel grid, one point per occupied voxel at the mean of
// the points that fell in it (x y z, mean intensity, and t = seconds from the first sweep's stamp
// to the first sweep that reached the voxel, so colouring by t shows where a revisit landed).
//
// Memory is bounded: at most max_voxels voxels (24 bytes each plus the hash node, ~60 bytes in
// all). When a new voxel would pass that, the grid is coarsened: the spacing doubles and every
// 2 x 2 x 2 block of voxels merges into one (means weighted by their counts), so a long walk keeps
// all of what it saw at a coarser grid instead of losing its last part. Lost sweeps are left out
// (their pose is only the prior). The output order is the voxel keys', so a run gives the same
// file every time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <unordered_map>

#include "armap/types/pose.hpp"
#include "armap/types/scan.hpp"
#include "armap/io/point_cloud.hpp"

namespace armap::odometry {

struct DecimatedMapParams {
  double voxel_m = 0.1;                // grid spacing: walls, doors and furniture stay readable (README)
  std::size_t max_voxels = 2'000'000;  // <= ~160 MB at the peak; a 30 s office walk needs 169,263 (README)
};

class DecimatedMap {
 public:
  // std::invalid_argument for a voxel outside 1 mm..100 m or max_voxels of 0.
  explicit DecimatedMap(const DecimatedMapParams& params = {});

  // Adds every finite point of `deskewed` (base frame at its stamp) moved by T_map_base.
  void add(const Scan& deskewed, const Pose3d& T_map_base);

  std::size_t voxels() const { return voxels_.size(); }
  double voxel_m() const { return voxel_m_; }  // the spacing now: params().voxel_m x 2^coarsenings()
  int coarsenings() const { return coarsenings_; }
  std::uint64_t points_added() const { return points_added_; }
  // Points that fell outside the grid's ±2^20 voxels (±105 km at 0.1 m).
  std::uint64_t points_dropped() const { return points_dropped_; }
  const DecimatedMapParams& params() const { return params_; }

  // One point per voxel, in key order; stamp_tst_us = the first sweep's stamp (none if empty).
  io::PointCloud cloud() const;

 private:
  struct Voxel {
    float dx = 0, dy = 0, dz = 0;  // summed offsets from the voxel's corner, m
    float intensity = 0;           // summed
    std::uint32_t count = 0;
    float t_s = 0;  // first sweep that reached it, s from first_stamp_tst_us_
  };

  // The voxel m falls in (created, coarsening the grid first if it is full) and m's offset from its
  // corner; nullptr outside the grid.
  Voxel* voxel_of(const Eigen::Vector3d& m, float t_s, Eigen::Vector3d& offset);
  void coarsen();

  DecimatedMapParams params_;
  double voxel_m_;
  int coarsenings_ = 0;
  std::unordered_map<std::uint64_t, Voxel> voxels_;
  std::uint64_t points_added_ = 0, points_dropped_ = 0;
  std::uint64_t last_key_ = 0;
  Voxel* last_voxel_ = nullptr;  // the voxel of last_key_
  bool have_stamp_ = false;
  TstUs first_stamp_tst_us_ = 0;
};

}  // namespace armap::odometry
