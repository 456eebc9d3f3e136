#include "armap/types/pose.hpp"

#include <algorithm>
#include <cmath>

namespace armap {

Pose3d Pose3d::from_xyz_rpy(const Eigen::Vector3d& xyz, double roll, double pitch, double yaw) {
  const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
  return {q, xyz};
}

Eigen::Isometry3d Pose3d::isometry() const {
  Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
  iso.linear() = q_.toRotationMatrix();
  iso.translation() = t_;
  return iso;
}

Eigen::Vector3d Pose3d::rpy() const {
  const Eigen::Matrix3d r = rotation_matrix();
  // R = Rz(y) Ry(p) Rx(r): r20 = -sin(p), r21 = cos(p) sin(r), r22 = cos(p) cos(r),
  // r10 = sin(y) cos(p), r00 = cos(y) cos(p).
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double roll = std::atan2(r(2, 1), r(2, 2));
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  return {roll, pitch, yaw};
}

Pose3d Pose3d::inverse() const {
  const Eigen::Quaterniond qi = q_.conjugate();
  return {qi, -(qi * t_)};
}

Pose3d interpolate(const Pose3d& a, const Pose3d& b, double s) {
  const Eigen::Vector3d t = (1.0 - s) * a.translation() + s * b.translation();
  return {a.rotation().slerp(s, b.rotation()), t};
}

Eigen::Quaterniond so3_exp(const Eigen::Vector3d& omega) {
  const double theta = omega.norm();
  if (theta < 1e-10) {
    // Second-order Taylor expansion keeps the result unit length to machine precision.
    Eigen::Quaterniond q(1.0 - theta * theta / 8.0, 0.5 * omega.x(), 0.5 * omega.y(), 0.5 * omega.z());
    return q.normalized();
  }
  const double half = 0.5 * theta;
  const Eigen::Vector3d v = std::sin(half) / theta * omega;
  return {std::cos(half), v.x(), v.y(), v.z()};
}

Eigen::Vector3d so3_log(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.normalized();
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // shortest rotation
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  if (s < 1e-10) return 2.0 * v / q.w();
  const double theta = 2.0 * std::atan2(s, q.w());
  return theta / s * v;
}

double rotation_angle_between(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return so3_log(a.conjugate() * b).norm();
}

}  // namespace armap
