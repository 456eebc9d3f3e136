#include "armap/odometry/lidar_mount_refinement.hpp"

namespace armap::odometry {

const char* to_string(MountRefinementState state) {
  switch (state) {
    case MountRefinementState::kCollecting:
      return "collecting";
    case MountRefinementState::kRefined:
      return "refined";
    case MountRefinementState::kRefused:
      return "refused";
    case MountRefinementState::kSkipped:
      return "skipped";
  }
  return "?";
}

LidarMountRefinement::LidarMountRefinement(const MountRefinementParams& params) : params_(params) {
  if (!params_.enabled) result_.state = MountRefinementState::kSkipped;
}

bool LidarMountRefinement::add_sweep(bool still, double elapsed_s, const Pose3d& T_map_base,
                                     const registration::FeatureMap& lead_map,
                                     const std::vector<Eigen::Vector3f>& other_edges_base,
                                     const std::vector<Eigen::Vector3f>& other_planars_base,
                                     const registration::RegistrationParams& registration_params) {
  if (!collecting()) return false;
  if (!still) {
    // The stand is over (or has not begun): pooled features no longer share one base pose.
    still_sweeps_ = 0;
    edges_.clear();
    planars_.clear();
  } else {
    if (still_sweeps_ == params_.map_sweeps) still_pose_ = T_map_base;
    if (still_sweeps_ >= params_.map_sweeps) {
      edges_.insert(edges_.end(), other_edges_base.begin(), other_edges_base.end());
      planars_.insert(planars_.end(), other_planars_base.begin(), other_planars_base.end());
    }
    ++still_sweeps_;
  }
  if (still_sweeps_ >= params_.map_sweeps + params_.pooled_sweeps) {
    registration::RegistrationParams p = registration_params;
    p.max_iterations = std::max(p.max_iterations, 30);
    registration::ScanToMapRegistration registration(p);
    result_.registration = registration.align(lead_map, edges_, planars_, still_pose_);
    const Pose3d correction = still_pose_.inverse() * result_.registration.T_map_base;
    const bool plausible = result_.registration.converged &&
                           correction.translation().norm() <= params_.max_translation_m &&
                           so3_log(correction.rotation()).norm() <= params_.max_rotation_rad;
    result_.state = plausible ? MountRefinementState::kRefined : MountRefinementState::kRefused;
    if (plausible) result_.correction = correction;
    edges_ = {};
    planars_ = {};
    return true;
  }
  if (elapsed_s > params_.give_up_s) {
    result_.state = MountRefinementState::kSkipped;
    edges_ = {};
    planars_ = {};
    return true;
  }
  return false;
}

}  // namespace armap::odometry
