// The IMU against the lidars: where the base frame (the IMU's) really sits relative to the frame
// the mapping called "base", from the IMU's own signals along the optimised trajectory.
//
// The odometry and the optimisation express every pose as T_map_base with the horizontal lidar at
// the rig file's T_base_lidar; no lidar-to-lidar term can move that mount, so an error in it is a
// body-fixed offset of the whole trajectory (the ATE floor of the simulated rigs: 5 mm and 0.15 deg
// per axis of mounting error give ~1 cm). The IMU sees it:
//
//   rotation (gyro hand-eye): the trajectory's rotation over a window, conjugated by the mount
//   rotation R_C, equals the gyro's integrated rotation less its bias:
//       log(R'(t0)^T R'(t1)) = R_C log(prod exp((w_i - b_g) dt))
//   translation (accelerometer lever arm): the base origin moves as p = p' + R' t_C, and the second
//   divided difference of its position over t-, t0, t+ (window half-width h) equals the tent-kernel
//   integral of its acceleration, R_B (f - b_a) + g:
//       dv' + dR' t_C = sum K(s_i) R_B(s_i) (f_i - b_a(s_i)) dt_i + g (h- + h+) / 2
// An axis the walk did not observe (observed_prior_ratio) is held at the rig's value.
//   with dv' and dR' the second divided differences of the trajectory's positions and rotation
//   matrices, b_a a bias linear in time and g gravity in the map frame: linear in t_C, b_a, g.
// Turns make the lever arm observable (a 1 rad/s yaw rate over 1 s windows moves a 1 cm lever by
// ~6 mm/s), the gait's sway and pitch its height a little; what the walk does not excite stays at
// the rig file's value through a prior (prior_*_sigma: the rig's mounting tolerance).
//
// Pure and deterministic: plain least squares on Eigen.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "armap/types/imu_sample.hpp"
#include "armap/types/pose.hpp"
#include "armap/types/time.hpp"

namespace armap::global_opt {

struct ImuMountParams {
  double rotation_window_s = 0.5;     // the gyro's increments against the trajectory's
  // h: the half-width of the second differences. 0.5-1 s measured alike on eleven walks, 0.3 s lost
  // half the gain on two, 2 s a third on one (core/global_opt/README.md "IMU mount").
  double translation_window_s = 0.7;
  // The rig's mounting tolerance: what the IMU's signals leave unobserved stays at the rig's value.
  double prior_translation_sigma_m = 0.01;
  double prior_rotation_sigma_rad = 0.0087;  // 0.5 deg
  double prior_accel_bias_sigma = 0.1;       // m/s^2, the turn-on bias (MTi-3 class: 0.02-0.05)
  // Gravity in the map frame about (0, 0, -9.80665): its direction to the map's levelling (0.3 m/s^2
  // ~ 1.7 deg), its magnitude as known (otherwise the accelerometer's z bias and g trade freely
  // while the rig stays level).
  double prior_gravity_tilt_sigma = 0.3;  // m/s^2, x and y
  double prior_gravity_z_sigma = 0.005;   // m/s^2
  double max_imu_gap_s = 0.05;               // a window with a longer gap in the IMU is skipped
  double outlier_sigmas = 5.0;               // a window this many residual RMS off is dropped
  std::size_t min_windows = 50;              // of each kind, or no estimate
  // An axis counts as observed when its sigma is at most prior / observed_prior_ratio; the others
  // are held at the rig's value (a walk's yaw turns leave the lever arm's height to the prior, and
  // a prior-sized guess there moves the whole trajectory, and the map aligned by it, by as much).
  double observed_prior_ratio = 3.0;
};

struct ImuMountEstimate {
  // C = T_basefile_base: the IMU's base frame in the frame the trajectory called base. The
  // corrected trajectory is T_map_base * C and a lidar's corrected mount C^-1 * T_base_lidar.
  Pose3d correction;
  // 1-sigma of C's rotation (rad, about its axes) and translation (m, base axes), with the prior;
  // the windows overlap, so the least-squares covariance is inflated by the overlap factor.
  Eigen::Vector3d sigma_rotation_rad = Eigen::Vector3d::Zero();
  Eigen::Vector3d sigma_translation_m = Eigen::Vector3d::Zero();
  // Per axis (x, y, z of the base): observed, or held at the rig's value (sigma is then what the
  // walk would have said of it before it was held).
  std::array<bool, 3> rotation_observed{}, translation_observed{};
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();         // rad/s
  Eigen::Vector3d accel_bias_start = Eigen::Vector3d::Zero();  // m/s^2, at the first stamp
  Eigen::Vector3d accel_bias_end = Eigen::Vector3d::Zero();    // at the last
  Eigen::Vector3d gravity_map = Eigen::Vector3d::Zero();       // m/s^2, map frame
  std::size_t rotation_windows = 0, translation_windows = 0;
  std::size_t rotation_outliers = 0, translation_outliers = 0;
  double rotation_rms_rad = 0.0;      // residual of a rotation window
  double translation_rms_m_s = 0.0;   // residual of a second difference (velocity units)
};

// stamps strictly increasing, one pose each (T_map_base of the trajectory); imu in time order
// (samples out of order or non-finite are skipped). nullopt, with `why_not` set, when fewer than
// min_windows windows of either kind have IMU samples throughout.
std::optional<ImuMountEstimate> estimate_imu_mount(const std::vector<TstUs>& stamps,
                                                   const std::vector<Pose3d>& T_map_base,
                                                   const std::vector<ImuSample>& imu, const ImuMountParams& params,
                                                   std::string* why_not = nullptr);

}  // namespace armap::global_opt
