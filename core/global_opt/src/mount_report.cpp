#include "armap/global_opt/mount_report.hpp"

#include <cstdio>
#include <numbers>

namespace armap::global_opt {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

// "[x, y, z]" with `decimals` digits after the point.
std::string list3(const Eigen::Vector3d& v, int decimals) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "[%.*f, %.*f, %.*f]", decimals, v.x(), decimals, v.y(), decimals, v.z());
  return buf;
}

std::string pose_lines(const std::string& indent, const Pose3d& T) {
  return indent + "xyz: " + list3(T.translation(), 6) + "\n" + indent + "rpy_deg: " + list3(T.rpy() * kDeg, 6) +
         "\n";
}

}  // namespace

std::string mount_rig_fragment(const std::string& lidar_id, const MountEstimate& mount) {
  return mount_rig_fragment({{lidar_id, mount.T_base_lidar}}, "global optimisation");
}

std::string mount_rig_fragment(const std::vector<std::pair<std::string, Pose3d>>& lidars, const std::string& origin) {
  std::string ids;
  for (const auto& [id, T] : lidars) ids += (ids.empty() ? "" : ", ") + id;
  std::string out = "# armap " + origin + ": the estimated mount of " + ids +
                    " (replace each one's T_base_lidar in the rig file with this)\nlidars:\n";
  for (const auto& [id, T] : lidars) out += "  - id: " + id + "\n    T_base_lidar:\n" + pose_lines("      ", T);
  return out;
}

std::string mounts_yaml(const std::string& lidar_id, const Pose3d& T_base_lidar_before, const MountEstimate& mount) {
  const Vector6d& s = mount.sigma;
  std::string out;
  out += "# armap global optimisation: mounts estimated over the whole walk (core/global_opt/README.md)\n";
  out += "lidars:\n";
  out += "  - id: " + lidar_id + "\n";
  out += "    used:  # the mount the odometry's points were in\n" + pose_lines("      ", T_base_lidar_before);
  out += "    estimate:  # T_base_lidar\n" + pose_lines("      ", mount.T_base_lidar);
  out += "    sigma:  # 1 sigma of delta, lidar axes\n";
  out += "      rotation_deg: " + list3(s.head<3>() * kDeg, 4) + "\n";
  out += "      translation_mm: " + list3(s.tail<3>() * 1e3, 3) + "\n";
  out += std::string("      covariance_ok: ") + (mount.covariance_ok ? "true" : "false") + "\n";
  out += "    correction:  # base frame: estimate = correction * used (armap-odom summary.json's convention)\n";
  out += "      translation_mm: " + list3(mount.correction.translation() * 1e3, 3) + "\n";
  out += "      rpy_deg: " + list3(mount.correction.rpy() * kDeg, 4) + "\n";
  out += "    delta:  # lidar frame: estimate = used * delta (rotation about the lidar's origin)\n";
  out += "      translation_mm: " + list3(mount.delta.translation() * 1e3, 3) + "\n";
  out += "      rpy_deg: " + list3(mount.delta.rpy() * kDeg, 4) + "\n";
  out += "    terms: " + std::to_string(mount.terms) + "\n";
  out += "imu_rotation: not_observable  # every term is lidar against lidar; the IMU (base) frame is the gauge\n";
  return out;
}

}  // namespace armap::global_opt
