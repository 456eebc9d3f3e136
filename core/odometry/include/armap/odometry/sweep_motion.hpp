// How base moved during one sweep, relative to the sweep's reference time: the model de-skew uses
// to bring every point to one instant.
//
// Rotation comes from the gyro when the IMU covers the sweep (bias-corrected, integrated in
// ImuBuffer), otherwise from the last sweep's angular rate; translation is the last velocity
// (walking speed changes little in 0.1 s). The model is tabulated every `step_us` over the sweep
// and interpolated linearly per point: over 1 ms a 2 rad/s turn rotates 2 mrad, and linear
// interpolation of the rotation matrix between table entries is off by ~theta^2/8 = 5e-7 rad,
// while a point costs a few multiply-adds instead of a slerp.
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

#include "armap/types/point.hpp"
#include "armap/types/pose.hpp"
#include "armap/types/time.hpp"
#include "armap/odometry/imu_buffer.hpp"

namespace armap::odometry {

class SweepMotion {
 public:
  SweepMotion() = default;

  // Rotation from the gyro (caller checked imu.covers(begin, end)), translation from the velocity
  // of base expressed in base at the reference time.
  static SweepMotion from_imu(const ImuBuffer& imu, const Eigen::Vector3d& gyro_bias, TstUs begin_tst_us,
                              TstUs end_tst_us, TstUs reference_tst_us, const Eigen::Vector3d& velocity_ref_m_s);
  // Constant angular rate and velocity (both in base at the reference time).
  static SweepMotion constant(const Eigen::Vector3d& rate_ref_rad_s, TstUs begin_tst_us, TstUs end_tst_us,
                              TstUs reference_tst_us, const Eigen::Vector3d& velocity_ref_m_s);

  // Pose of base at time t (ns, absolute) in base at the reference time; clamped to the table.
  Pose3d at(std::int64_t t_ns) const;

  // Moves points of one lidar scan (lidar frame, times stamp_tst_us*1000 + dt_ns) into base at
  // the reference time. Non-finite points are dropped. out is cleared first.
  void deskew(std::span<const LidarPoint> points, TstUs stamp_tst_us, const Pose3d& T_base_lidar,
              std::vector<Eigen::Vector3f>& out) const;
  // The same, keeping every LidarPoint field; dt_ns becomes the offset from the reference time.
  void deskew_points(std::span<const LidarPoint> points, TstUs stamp_tst_us, const Pose3d& T_base_lidar,
                     std::vector<LidarPoint>& out) const;

 private:
  struct Entry {
    Eigen::Matrix3f rotation;
    Eigen::Vector3f translation;
  };
  void fill_translation(const Eigen::Vector3d& velocity_ref_m_s);
  void lookup(std::int64_t t_ns, Eigen::Matrix3f& rotation, Eigen::Vector3f& translation) const;

  static constexpr TstUs kStepUs = 1000;
  TstUs begin_tst_us_ = 0;
  TstUs reference_tst_us_ = 0;
  std::vector<Entry> table_;  // table_[i] at begin + i * kStepUs
};

}  // namespace armap::odometry
