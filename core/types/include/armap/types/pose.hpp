// Rigid-body poses on Eigen.
//
// Convention (rig.md): a pose is T_parent_child and maps points of `child` into `parent`:
//   p_parent = T_parent_child * p_child.
// Quaternions are Hamilton (Eigen's). Roll/pitch/yaw follow ROS/URDF: R = Rz(yaw) Ry(pitch) Rx(roll).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace armap {

class Pose3d {
 public:
  Pose3d() : q_(Eigen::Quaterniond::Identity()), t_(Eigen::Vector3d::Zero()) {}
  Pose3d(const Eigen::Quaterniond& rotation, const Eigen::Vector3d& translation)
      : q_(rotation.normalized()), t_(translation) {}
  Pose3d(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation)
      : q_(Eigen::Quaterniond(rotation).normalized()), t_(translation) {}
  explicit Pose3d(const Eigen::Isometry3d& iso) : Pose3d(Eigen::Matrix3d(iso.linear()), iso.translation()) {}

  static Pose3d identity() { return {}; }
  // Translation in metres, angles in radians, R = Rz(yaw) Ry(pitch) Rx(roll).
  static Pose3d from_xyz_rpy(const Eigen::Vector3d& xyz, double roll, double pitch, double yaw);

  const Eigen::Quaterniond& rotation() const { return q_; }
  const Eigen::Vector3d& translation() const { return t_; }
  Eigen::Matrix3d rotation_matrix() const { return q_.toRotationMatrix(); }
  Eigen::Isometry3d isometry() const;
  Eigen::Matrix4d matrix() const { return isometry().matrix(); }
  // Roll, pitch, yaw (radians) of the rotation, pitch in [-pi/2, pi/2].
  Eigen::Vector3d rpy() const;

  Pose3d inverse() const;
  Pose3d operator*(const Pose3d& other) const { return {q_ * other.q_, t_ + q_ * other.t_}; }
  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const { return q_ * p + t_; }

 private:
  Eigen::Quaterniond q_;
  Eigen::Vector3d t_;
};

// True when every coefficient (quaternion and translation) is finite: registration and odometry
// refuse a pose that is not.
inline bool pose_finite(const Pose3d& T) { return T.rotation().coeffs().allFinite() && T.translation().allFinite(); }

// Interpolates a at s=0 to b at s=1: translation linearly, rotation by slerp (shortest arc).
Pose3d interpolate(const Pose3d& a, const Pose3d& b, double s);

// SO(3) exponential and logarithm (axis-angle vector <-> rotation), exact near zero.
Eigen::Quaterniond so3_exp(const Eigen::Vector3d& omega);
Eigen::Vector3d so3_log(const Eigen::Quaterniond& q);

// The cross-product matrix: so3_hat(v) * w = v x w.
inline Eigen::Matrix3d so3_hat(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// Angle of the relative rotation between a and b, radians, in [0, pi].
double rotation_angle_between(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

}  // namespace armap
