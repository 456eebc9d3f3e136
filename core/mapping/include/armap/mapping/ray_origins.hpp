// Where each point's ray started: the stable map's free-space evidence (core/stable_map) needs the
// lidar's position at the point's own firing time, which for a walking operator moves ~12 cm during
// a 0.1 s sweep. The de-skewed sweep gives the point in base at the sweep's stamp and its time
// offset; the lidar's position then is the base pose at stamp + dt (interpolated between the
// sweeps' poses) times the lidar's mounting, expressed in the map frame.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "armap/types/pose.hpp"
#include "armap/types/scan.hpp"
#include "armap/types/time.hpp"

namespace armap::mapping {

class RayOrigins {
 public:
  // stamps (increasing) and poses (T_map_base) of every sweep; lidar_in_base: each rig lidar's
  // position in base (T_base_lidar's translation), indexed by LidarPoint::lidar_id.
  // std::invalid_argument when sizes disagree or stamps do not increase.
  RayOrigins(std::span<const TstUs> stamps, std::span<const Pose3d> poses, std::vector<Eigen::Vector3d> lidar_in_base);

  // Sweep k's points (base frame at its stamp) in the map frame, and each one's ray origin. The
  // base pose is sampled every kStepUs across the sweep (a table, not a slerp per point): the
  // origin is within ~1 mm of exact at walking speed. A point of an unknown lidar gets a NaN origin
  // (no free-space evidence from it).
  void to_map(std::size_t k, const Scan& base_scan, std::vector<Eigen::Vector3f>& points,
              std::vector<Eigen::Vector3f>& origins) const;

  Pose3d pose_at(TstUs t) const;  // T_map_base, clamped to the first and last sweep

  static constexpr TstUs kStepUs = 10'000;

 private:
  std::vector<TstUs> stamps_;
  std::vector<Pose3d> poses_;
  std::vector<Eigen::Vector3d> lidar_in_base_;
};

}  // namespace armap::mapping
