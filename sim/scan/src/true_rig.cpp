#include "true_rig.hpp"

#include <algorithm>

namespace armap::sim {
namespace {

double clamped_normal(Random& rng, double sigma) { return sigma * std::clamp(rng.normal(), -3.0, 3.0); }

Pose3d perturb(const Pose3d& nominal, double t_sigma, double r_sigma, Random& rng) {
  const Eigen::Vector3d dt(clamped_normal(rng, t_sigma), clamped_normal(rng, t_sigma), clamped_normal(rng, t_sigma));
  const Eigen::Vector3d dr(clamped_normal(rng, r_sigma), clamped_normal(rng, r_sigma), clamped_normal(rng, r_sigma));
  // The error is a small motion of the sensor in its own frame.
  return nominal * Pose3d(so3_exp(dr), dt);
}

}  // namespace

config::RigConfig perturb_mountings(const config::RigConfig& nominal, const MountingError& error, Random& rng) {
  config::RigConfig rig = nominal;
  for (auto& lidar : rig.lidars) {
    lidar.T_base_lidar =
        perturb(lidar.T_base_lidar, error.lidar_translation_sigma_m, error.lidar_rotation_sigma_rad, rng);
  }
  for (auto& lens : rig.camera.lenses) {
    lens.T_base_cam = perturb(lens.T_base_cam, error.lens_translation_sigma_m, error.lens_rotation_sigma_rad, rng);
  }
  return rig;
}

}  // namespace armap::sim
