#include "armap/odometry/odometry_front_end.hpp"

#include <algorithm>

namespace armap::odometry {

OdometryFrontEnd::OdometryFrontEnd(const config::RigConfig& rig, const OdometryParams& params)
    : params_(params), odometry_(rig, params), assembler_(static_cast<int>(rig.lidars.size())) {}

void OdometryFrontEnd::add_scan(Scan scan) {
  ++counters_.scans_in;
  if (scan.lidar_id >= 32 || ((params_.lidar_mask >> scan.lidar_id) & 1u) == 0) {
    ++counters_.scans_masked;
    return;
  }
  newest_scan_tst_us_ = std::max(newest_scan_tst_us_, scan.stamp_tst_us);
  assembler_.add(std::move(scan));
}

void OdometryFrontEnd::add_imu(const ImuSample& sample) {
  ++counters_.imu_in;
  odometry_.add_imu(sample);
}

bool OdometryFrontEnd::poll(OdometryResult& out) {
  Sweep sweep;
  while (assembler_.pop(sweep, finished_)) ready_.push_back(std::move(sweep));
  if (ready_.empty()) return false;
  const Sweep& next = ready_.front();
  const bool imu_ready = !params_.use_imu || odometry_.imu_newest_tst_us() >= next.end_tst_us;
  const bool waited_enough = newest_scan_tst_us_ > next.end_tst_us + params_.imu_wait_us;
  if (!imu_ready && !waited_enough && !finished_) return false;
  if (!odometry_.imu_covers(next.begin_tst_us, next.end_tst_us)) ++counters_.sweeps_without_imu;
  odometry_.process(next, out);
  ready_.pop_front();
  ++counters_.sweeps_out;
  return true;
}

}  // namespace armap::odometry
