#include "armap/odometry/odometry_tally.hpp"

namespace armap::odometry {

void OdometryTally::add(const OdometryResult& r) {
  const bool first = sweeps() == 0;
  ++health_[static_cast<std::size_t>(r.health)];
  degenerate_ += (r.flags & kFlagDegenerate) != 0;
  no_imu_ += (r.flags & kFlagNoImu) != 0;
  jumps_ += (r.flags & kFlagJump) != 0;
  resets_ += (r.flags & kFlagMapReset) != 0;
  const Eigen::Vector3d position = r.T_map_base.translation();
  if (first) {
    first_tst_us_ = r.stamp_tst_us;
  } else {
    path_m_ += (position - last_position_).norm();
  }
  last_tst_us_ = r.stamp_tst_us;
  last_position_ = position;
}

}  // namespace armap::odometry
