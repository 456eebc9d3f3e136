// What a run's sweeps add up to, for armap-odom's progress line and summary.json: sweeps per
// health, flag counts, the time span and the path length of the estimate.
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "armap/types/time.hpp"
#include "armap/odometry/odometry_result.hpp"

namespace armap::odometry {

class OdometryTally {
 public:
  void add(const OdometryResult& result);

  std::uint64_t sweeps() const { return health_[0] + health_[1] + health_[2]; }
  std::uint64_t health(Health h) const { return health_[static_cast<std::size_t>(h)]; }
  std::uint64_t degenerate() const { return degenerate_; }
  std::uint64_t no_imu() const { return no_imu_; }
  std::uint64_t jumps() const { return jumps_; }
  std::uint64_t map_resets() const { return resets_; }
  double duration_s() const { return sweeps() == 0 ? 0.0 : tst_to_seconds(last_tst_us_ - first_tst_us_); }
  double path_m() const { return path_m_; }  // sum of the distances between consecutive poses

 private:
  std::array<std::uint64_t, 3> health_{};  // tracking, degraded, lost
  std::uint64_t degenerate_ = 0, no_imu_ = 0, jumps_ = 0, resets_ = 0;
  TstUs first_tst_us_ = 0, last_tst_us_ = 0;
  double path_m_ = 0;
  Eigen::Vector3d last_position_ = Eigen::Vector3d::Zero();
};

}  // namespace armap::odometry
