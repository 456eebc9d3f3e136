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
  // Fewer matched features than this and the registration is not trusted (lost): a 16-beam indoor
  // sweep gives thousands; a lidar facing a wall at 0.5 m gives tens.
  int min_matches = 150;
  // A correction of the prior beyond these is a jump: flagged, and rejected (lost) beyond twice
  // them. Walking at 1.5 m/s the constant-velocity prior is off by a few cm; a turn the gyro saw
  // is off by well under a degree.
  double jump_translation_m = 0.25;
  double jump_rotation_rad = 0.087;  // 5 deg
  // Inlier planar rms above this: the scan fits the map badly (degraded). Range noise is 1 cm.
  double max_planar_rms_m = 0.06;
  double min_inlier_fraction = 0.4;
  // Consecutive lost sweeps before the local map is dropped and rebuilt at the predicted pose.
  int lost_sweeps_before_reset = 20;
  // Lidar-side stillness for the gyro bias: motion per sweep below these.
  double still_translation_m = 0.004;
  double still_rotation_rad = 0.002;
};

struct OdometryParams {
  features::FeatureParams features;
  registration::FeatureMapParams map;
  registration::RegistrationParams registration;
  GyroBiasParams gyro_bias;
  HealthParams health;
  MountCalibrationParams mount_calibration;
  MotionFilterParams motion;
  bool use_imu = true;  // false: rotation prior and de-skew from the last sweep's motion only
  bool deskew = true;   // false: every point taken at the reference time (for the ablation)
  // De-skew and register a second time when the registered velocity differs from the one the
  // sweep was de-skewed with by more than this (0.3 m/s = 15 mm of skew at a rotation's ends).
  // Measured on the office walk: 0.1 m/s fires on 60 % of the sweeps (the gait's speed swings) for
  // no gain (ATE 11.6 against 11.2 mm) at +45 % time; 0.3 m/s fires on starts and stops only.
  double redeskew_velocity_change_m_s = 0.3;
  std::uint32_t lidar_mask = 0xFFFFFFFFu;  // bit i: use rig lidar i (e.g. 1 = horizontal only)
  // How long (lidar time) a sweep waits for IMU samples to cover it before it runs without them.
  std::int64_t imu_wait_us = 300'000;
};

}  // namespace armap::odometry
