// Everything the odometry can be told, with the defaults the figures in docs/odometry.md were
// measured with.
#pragma once

#include <cstdint>

#include "armap/features/feature_params.hpp"
#include "armap/odometry/gyro_bias_estimator.hpp"
#include "armap/odometry/lidar_mount_calibration.hpp"
#include "armap/odometry/motion_filter.hpp"
#include "armap/registration/feature_map.hpp"
#include "armap/registration/scan_to_map.hpp"

namespace armap::odometry {

struct HealthParams {
  int min_matches = 150;              // fewer matched features: not trusted (lost)
  double jump_translation_m = 0.25;   // a correction of the prior beyond this is a jump (lost beyond twice)
  double jump_rotation_rad = 0.087;   // 5 deg, likewise
  double max_planar_rms_m = 0.06;     // inlier planar rms above: the scan fits the map badly (degraded)
  double min_inlier_fraction = 0.2;   // likewise (docs/odometry.md "Health": healthy sweeps >= 0.25)
  int lost_sweeps_before_reset = 20;  // lost in a row before the local map is rebuilt at the prior
  double still_translation_m = 0.004;  // lidar-side stillness (for the stand detector): motion per sweep
  double still_rotation_rad = 0.002;   // below these
};

struct OdometryParams {
  features::FeatureParams features;
  registration::FeatureMapParams map;
  registration::RegistrationParams registration;
  GyroBiasParams gyro_bias;
  HealthParams health;
  MountCalibrationParams mount_calibration;
  MotionFilterParams motion;
  bool use_imu = true;  // false: constant-velocity model, rotation from the last sweeps' motion
  bool deskew = true;   // false: every point taken at the reference time (for the ablation)
  // De-skew and register again when the registration's velocity departs from the de-skew's by
  // more than this (docs/odometry.md "Re-de-skew": 15 mm of skew at a rotation's ends).
  double redeskew_velocity_change_m_s = 0.3;
  std::uint32_t lidar_mask = 0xFFFFFFFFu;  // bit i: use rig lidar i (e.g. 1 = horizontal only)
  std::int64_t imu_wait_us = 300'000;      // lidar time a sweep waits for the IMU to cover it
};

}  // namespace armap::odometry
