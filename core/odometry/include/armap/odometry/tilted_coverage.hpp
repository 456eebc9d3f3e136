// Where the tilted lidar has looked, on a top-view grid of the map frame, and how much of the
// ground around the operator it has not covered yet: the pad's NOT_COVERED_BY_TILTED guidance.
//
// The horizontal RS-16 sees walls at shoulder height; the floor near the operator, the ceiling,
// low furniture and everything above or below its +-15 deg fan come from the lidar tilted 25 deg
// (paper III), whose fan reaches the floor from ~2 m ahead and the ceiling behind. Walking
// forward, every place is swept before the operator reaches it; walking backwards or sideways,
// turning on the spot in a doorway, or with the tilted lidar blocked, the operator can stand where
// it never looked, and the map will have no floor or ceiling there. The grid counts the tilted
// lidar's points per cell that lie well below the base (the floor and what stands on it: a top view
// of ceiling points would call the floor behind the operator covered, as the fan's rear half looks
// up), decimated, within a range where its points are dense; a cell is covered once it has
// `min_points`. The figure is the share of cells within `radius_m` of the operator that are not
// covered. (The map frame's z is up: the odometry levels its first pose with the IMU.)
//
// Pure and deterministic; memory grows with the area walked (a few bytes per 0.5 m cell).
#pragma once

#include <cstdint>
#include <unordered_map>

#include "armap/types/pose.hpp"
#include "armap/types/scan.hpp"

namespace armap::odometry {

struct TiltedCoverageParams {
  double cell_m = 0.5;
  double radius_m = 1.5;      // the place around the operator that must be covered
  double max_range_m = 10.0;  // farther points are too sparse to call a cell covered
  double below_base_m = 0.5;  // a point counts this far below the base origin or more
  int min_points = 8;         // tilted points in a cell to call it covered
  int keep_every = 4;         // one tilted point in this many is counted
};

class TiltedCoverage {
 public:
  explicit TiltedCoverage(std::uint8_t tilted_lidar_id, const TiltedCoverageParams& params = {});

  // One sweep's de-skewed points (in base at the sweep's pose) and that pose.
  void add_sweep(const Scan& deskewed_base, const Pose3d& T_map_base);
  // Share (0..1) of cells within radius_m of `position_map` (top view) the tilted lidar has not
  // covered.
  double uncovered_share(const Eigen::Vector3d& position_map) const;
  std::size_t covered_cells() const { return covered_; }

 private:
  static std::int64_t key(std::int32_t i, std::int32_t j) {
    return (static_cast<std::int64_t>(i) << 32) ^ static_cast<std::uint32_t>(j);
  }
  std::int32_t cell_of(double v) const;

  std::uint8_t tilted_;
  TiltedCoverageParams params_;
  std::unordered_map<std::int64_t, std::uint16_t> counts_;
  std::size_t covered_ = 0;
  std::uint64_t seen_ = 0;  // tilted points met (for keep_every)
};

}  // namespace armap::odometry
