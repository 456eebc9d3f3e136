#include "visible_fallback.hpp"

#include "armap/config/rig_config.hpp"
#include "armap/eval/trajectory.hpp"
#include "armap/eval/visible_surface.hpp"

namespace armap::tools {

std::vector<Eigen::Vector3f> cast_visible_surface(const eval::GroundTruthSurface& gt, const std::string& trajectory_path,
                                                  const std::string& extrinsics_path) {
  const config::RigConfig rig = config::load_rig_config(extrinsics_path);
  std::vector<eval::LidarBeams> lidars;
  for (const config::LidarConfig& l : rig.lidars) {
    eval::LidarBeams b;
    b.T_base_lidar = l.T_base_lidar;
    b.elevation_rad.assign(l.nominal_vertical_angles_rad.begin(), l.nominal_vertical_angles_rad.end());
    b.min_range_m = l.range_min_m;
    b.max_range_m = l.range_max_m;
    lidars.push_back(b);
  }
  std::vector<Pose3d> poses;
  double next_s = -1e300;
  for (const eval::StampedPose& p : eval::load_tum_trajectory(trajectory_path)) {
    if (p.t_s < next_s) continue;
    poses.push_back(p.pose);
    next_s = p.t_s + kVisibilityPoseStepS;
  }
  const std::vector<std::uint8_t> flags = eval::ray_cast_visible(gt.points(), poses, lidars);
  std::vector<Eigen::Vector3f> visible;
  for (std::size_t i = 0; i < flags.size(); ++i) {
    if (flags[i]) visible.push_back(gt.points()[i]);
  }
  return visible;
}

}  // namespace armap::tools
