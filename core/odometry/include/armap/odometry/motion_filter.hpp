// The motion state of base between sweeps and how well it is known: an error-state Kalman filter
// over the IMU (Sola, "Quaternion kinematics for the error-state Kalman filter", 2017, sec. 5-7),
// whose measurement is the scan-to-map registration of each sweep.
//
// Why: the registration alone cannot tell how far the operator walked along a bare corridor (the
// walls constrain only the other five directions), and a constant-velocity prior held there keeps
// whatever velocity the last sweep happened to have. The accelerometer sees every start, stop and
// step; integrated between sweeps (0.1 s) it predicts the position to a few millimetres, so the
// registration's prior is good where the scan is weak, and the registration corrects velocity and
// biases where the scan is strong (docs/odometry.md, "Corridor rings").
//
// Error state (15): rotation (map axes, R <- exp(dtheta) R: the registration's perturbation),
// position (map), velocity (map), gyro bias, accelerometer bias (base). Without IMU the filter runs
// a constant-velocity, constant-rate model with acceleration noise instead.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "armap/types/pose.hpp"
#include "armap/types/time.hpp"
#include "armap/odometry/imu_buffer.hpp"

namespace armap::odometry {

struct MotionFilterParams {
  double gravity_m_s2 = 9.80665;
  // IMU white noise densities: the MTi 1-series datasheet's figures times 5, which covers the
  // sample-timing error of SendLatest stamping and the gait's vibration (docs/odometry.md).
  double gyro_noise_rad_s_sqrt_hz = 6e-4;
  double accel_noise_m_s2_sqrt_hz = 6e-3;
  double gyro_bias_walk_rad_s2_sqrt_hz = 2e-5;
  double accel_bias_walk_m_s3_sqrt_hz = 2e-4;
  // Without IMU: white acceleration and angular acceleration of a walking operator (0.15 m/s and
  // 0.03 rad of change over a 0.1 s sweep at one sigma).
  double walk_accel_m_s2_sqrt_hz = 0.5;
  double walk_angular_accel_rad_s2_sqrt_hz = 1.5;
  // Initial uncertainty: a recording starts standing (rig procedure), with the datasheet's turn-on
  // biases (0.2 deg/s, 0.02 m/s^2) at three sigma.
  double initial_velocity_m_s = 0.3;
  double initial_tilt_rad = 0.01;
  double initial_yaw_rad = 1e-4;  // the map's yaw is defined by the first pose
  double initial_gyro_bias_rad_s = 0.006;
  double initial_accel_bias_m_s2 = 0.05;
};

using Matrix15d = Eigen::Matrix<double, 15, 15>;
using Vector15d = Eigen::Matrix<double, 15, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

class MotionFilter {
 public:
  explicit MotionFilter(const MotionFilterParams& params = {});

  // Starts the filter at rest with the given pose at `tst_us`.
  void initialise(const Pose3d& T_map_base, TstUs tst_us);
  bool initialised() const { return initialised_; }

  // Moves the state forward to `to_tst_us`: through the IMU's samples (linear between them) when
  // `imu` covers the interval, else with the constant-velocity, constant-rate model. Returns
  // whether the IMU was used. A time not after the filter's is a no-op.
  bool predict(const ImuBuffer* imu, TstUs to_tst_us);

  // The pose block of the state: the registration's prior.
  const Pose3d& pose() const { return T_map_base_; }
  Matrix6d pose_covariance() const { return P_.topLeftCorner<6, 6>(); }
  // Fuses a registered pose: T_posterior is the registration's answer (computed with this filter's
  // pose prior), lidar_information the registration's own information about it (6x6, rotation then
  // translation, map axes). Velocity and biases follow through the filter's correlations.
  void update(const Pose3d& T_posterior, const Matrix6d& lidar_information);

  TstUs tst_us() const { return tst_us_; }
  const Eigen::Vector3d& velocity_map() const { return v_map_; }
  Eigen::Vector3d velocity_base() const { return T_map_base_.rotation().conjugate() * v_map_; }
  const Eigen::Vector3d& gyro_bias() const { return b_g_; }
  const Eigen::Vector3d& accel_bias() const { return b_a_; }
  // Angular rate of base (base frame): the last IMU sample's, bias-corrected, or the no-IMU model's.
  const Eigen::Vector3d& rate_base() const { return rate_base_; }
  // Without IMU the angular rate is not part of the state: the odometry sets it from the last
  // sweeps' rotation.
  void set_rate_base(const Eigen::Vector3d& rate_rad_s) { rate_base_ = rate_rad_s; }
  const Matrix15d& covariance() const { return P_; }
  // Without IMU the velocity is not filtered but measured: the last sweep's displacement over its
  // interval (LOAM's constant-velocity model), with this uncertainty and no correlation.
  void set_velocity(const Eigen::Vector3d& v_map, double sigma_m_s);

 private:
  void step_imu(const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel, double dt_s);
  void step_constant(double dt_s);

  MotionFilterParams params_;
  bool initialised_ = false;
  TstUs tst_us_ = 0;
  Pose3d T_map_base_;
  Eigen::Vector3d v_map_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_g_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_a_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d rate_base_ = Eigen::Vector3d::Zero();
  Matrix15d P_ = Matrix15d::Identity();
};

}  // namespace armap::odometry
