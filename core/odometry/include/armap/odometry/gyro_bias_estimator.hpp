// Gyro bias from the moments the operator stands still, kept updated over the walk.
//
// The MTi-3's turn-on bias is ~0.2 deg/s per axis with 10 deg/h in-run stability (datasheet,
// sim/sensors Mti3NoiseModel); integrated over a 0.1 s sweep the turn-on bias alone skews the
// far end of a 20 m range by 7 mm, and the motion prior by the same angle. A walking operator
// never holds still on the gyro's scale, so stillness is tested on a whole window: the rate's
// spread and the specific force's spread below what a person's body sway produces (both measured
// against the simulator's gait, docs/odometry.md), and the lidar's own verdict (`set_lidar_still`)
// when the odometry has one. Each still window moves the estimate toward the window's mean rate
// with a weight that grows with the window count, so one long stop dominates a short one.
#pragma once

#include <cstdint>
#include <deque>

#include <Eigen/Core>

#include "armap/types/imu_sample.hpp"

namespace armap::odometry {

struct GyroBiasParams {
  double window_s = 1.0;
  // White gyro noise at 100 Hz is 0.007 deg/s/sqrt(Hz) * 10 = 0.07 deg/s = 1.2e-3 rad/s per sample;
  // standing with a backpack on sways at ~0.5-2 deg/s. 5e-3 rad/s (0.29 deg/s) sits between the two.
  double max_rate_std_rad_s = 5e-3;
  // Specific-force spread: noise 120 ug/sqrt(Hz) * 10 = 0.012 m/s^2 per sample; walking > 0.5.
  double max_accel_std_m_s2 = 0.05;
  double max_bias_rad_s = 0.05;  // 2.9 deg/s: far above any MTi-3 bias; a larger "bias" is motion
};

class GyroBiasEstimator {
 public:
  explicit GyroBiasEstimator(const GyroBiasParams& params = {});

  void add(const ImuSample& sample);
  // The odometry's own motion test (true: the last sweeps moved less than a few mm and mrad).
  void set_lidar_still(bool still) { lidar_still_ = still; }

  const Eigen::Vector3d& bias() const { return bias_; }
  bool standing_still() const { return still_; }
  std::uint64_t updates() const { return updates_; }

 private:
  void evaluate_window();

  GyroBiasParams params_;
  std::deque<ImuSample> window_;
  Eigen::Vector3d bias_ = Eigen::Vector3d::Zero();
  bool still_ = false;
  bool lidar_still_ = true;  // unknown until the odometry says otherwise
  std::uint64_t updates_ = 0;
};

}  // namespace armap::odometry
