#include "armap/odometry/odometry_front_end.hpp"

#include <algorithm>

namespace armap::odometry {

TstUs rotation_period_us(const config::RigConfig& rig) {
  const int rpm = rig.lidars.empty() ? 600 : rig.lidars.front().rpm;
  return 60'000'000 / std::max(rpm, 1);
}

OdometryFrontEnd::OdometryFrontEnd(const config::RigConfig& rig, const OdometryParams& params)
    : params_(params),
      odometry_(rig, params),
      rotation_period_us_(rotation_period_us(rig)),
      assembler_(static_cast<int>(rig.lidars.size()), rotation_period_us_) {}

void OdometryFrontEnd::add_scan(Scan scan) {
  ++counters_.scans_in;
  if (!lidar_in_mask(params_.lidar_mask, scan.lidar_id)) {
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
  if (ready_.empty()) {
    if (finished_) odometry_.end_of_input();
    return false;
  }
  const Sweep& next = ready_.front();
  // A primary rotation cut to less than half a turn (the first or last of a recording, a long
  // packet loss) constrains the pose in only part of the view: registered on its own it can pull
  // the pose by decimetres (measured: the last 4 % of a rotation at the end of an office walk
  // gave a 13 cm error). Such sweeps are skipped, counted, and their IMU samples still used.
  if (under_half_a_turn(next, rotation_period_us_)) {
    ready_.pop_front();
    ++counters_.partial_sweeps_skipped;
    return poll(out);
  }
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
