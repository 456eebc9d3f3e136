#include "armap/mapping/mount_uncertainty.hpp"

#include <cmath>
#include <numbers>

namespace armap::mapping {

config::MountEstimate mount_in_rig_terms(const std::string& lidar_id, const global_opt::MountEstimate& estimate) {
  config::MountEstimate out;
  out.id = lidar_id;
  out.T_base_lidar = estimate.T_base_lidar;
  if (!estimate.covariance_ok) return out;
  const Eigen::Matrix3d R = estimate.T_base_lidar.rotation_matrix();
  const Eigen::Matrix3d cov_w = estimate.covariance.topLeftCorner<3, 3>();
  const Eigen::Matrix3d cov_v = estimate.covariance.bottomRightCorner<3, 3>();
  const Eigen::Matrix3d cov_t = R * cov_v * R.transpose();
  // d rpy / d w at the estimate, central differences (rpy is smooth away from pitch = +-90 deg,
  // which a mount tilted 25 deg is far from).
  constexpr double h = 1e-6;
  Eigen::Matrix3d J;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d step = h * Eigen::Vector3d::Unit(i);
    const Eigen::Vector3d plus = (estimate.T_base_lidar * Pose3d(so3_exp(step), Eigen::Vector3d::Zero())).rpy();
    const Eigen::Vector3d minus = (estimate.T_base_lidar * Pose3d(so3_exp(-step), Eigen::Vector3d::Zero())).rpy();
    Eigen::Vector3d d = plus - minus;
    for (int k = 0; k < 3; ++k) d(k) = std::remainder(d(k), 2.0 * std::numbers::pi);
    J.col(i) = d / (2.0 * h);
  }
  const Eigen::Matrix3d cov_rpy = J * cov_w * J.transpose();
  std::array<double, 3> st{}, sr{};
  for (int k = 0; k < 3; ++k) {
    st[static_cast<std::size_t>(k)] = std::sqrt(std::max(0.0, cov_t(k, k)));
    sr[static_cast<std::size_t>(k)] = std::sqrt(std::max(0.0, cov_rpy(k, k))) * 180.0 / std::numbers::pi;
  }
  out.sigma_translation_m = st;
  out.sigma_rpy_deg = sr;
  return out;
}

}  // namespace armap::mapping
