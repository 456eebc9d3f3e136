#include "armap/odometry/lidar_mount_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>

namespace armap::odometry {
namespace {

std::vector<Eigen::Vector3f> every_nth(const std::vector<Eigen::Vector3f>& in, int n) {
  std::vector<Eigen::Vector3f> out;
  out.reserve(in.size() / static_cast<std::size_t>(n) + 1);
  for (std::size_t i = 0; i < in.size(); i += static_cast<std::size_t>(n)) out.push_back(in[i]);
  return out;
}

// How far the heading (yaw of base's x axis) of the kept sweeps ranges, unwrapped along the walk.
double heading_span_rad(const std::vector<registration::MountObservation>& kept) {
  double unwrapped = 0, lowest = 0, highest = 0;
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const Eigen::Vector3d forward = kept[i].T_map_base.rotation() * Eigen::Vector3d::UnitX();
    const double yaw = std::atan2(forward.y(), forward.x());
    unwrapped = i == 0 ? yaw : unwrapped + std::remainder(yaw - unwrapped, 2.0 * std::numbers::pi);
    lowest = i == 0 ? unwrapped : std::min(lowest, unwrapped);
    highest = i == 0 ? unwrapped : std::max(highest, unwrapped);
  }
  return highest - lowest;
}

}  // namespace

const char* to_string(MountCalibrationState state) {
  switch (state) {
    case MountCalibrationState::kCollecting:
      return "collecting";
    case MountCalibrationState::kCalibrated:
      return "calibrated";
    case MountCalibrationState::kRefused:
      return "refused";
    case MountCalibrationState::kSkipped:
      return "skipped";
  }
  return "?";
}

LidarMountCalibration::LidarMountCalibration(const MountCalibrationParams& params) : params_(params) {
  if (!params_.enabled) result_.state = MountCalibrationState::kSkipped;
  next_attempt_s_ = params_.attempt_every_s;
}

bool LidarMountCalibration::add_sweep(double elapsed_s, bool tracked, const Pose3d& T_map_base,
                                      const registration::FeatureMap& lead_map,
                                      const std::vector<Eigen::Vector3f>& other_edges_base,
                                      const std::vector<Eigen::Vector3f>& other_planars_base,
                                      const registration::RegistrationParams& registration_params) {
  if (!collecting()) return false;
  result_.elapsed_s = elapsed_s;
  const bool has_other = !other_edges_base.empty() || !other_planars_base.empty();
  if (tracked && has_other && sweeps_seen_++ % params_.keep_every_sweeps == 0) {
    kept_.push_back({T_map_base, other_edges_base, every_nth(other_planars_base, params_.keep_every_planar)});
    result_.kept_sweeps = static_cast<int>(kept_.size());
  }
  const bool last = elapsed_s >= params_.give_up_s;
  if (elapsed_s < next_attempt_s_ && !last) return false;
  next_attempt_s_ = elapsed_s + params_.attempt_every_s;
  return attempt(lead_map, registration_params, last);
}

void LidarMountCalibration::end_of_input(const registration::FeatureMap& lead_map,
                                         const registration::RegistrationParams& params) {
  if (collecting()) attempt(lead_map, params, true);
}

bool LidarMountCalibration::attempt(const registration::FeatureMap& lead_map,
                                    const registration::RegistrationParams& registration_params, bool last) {
  if (static_cast<int>(kept_.size()) < params_.min_kept_sweeps) {
    if (last) finish(kept_.empty() ? MountCalibrationState::kSkipped : MountCalibrationState::kRefused);
    return last;
  }
  ++result_.attempts;
  registration::RegistrationParams params = registration_params;
  params.match.max_correspondence_m = params_.max_correspondence_m;
  const auto full = registration::register_mount(lead_map, kept_, Pose3d::identity(), params, params_.max_iterations);
  std::vector<registration::MountObservation> halves[2];
  for (std::size_t i = 0; i < kept_.size(); ++i) halves[i % 2].push_back(kept_[i]);
  const auto odd = registration::register_mount(lead_map, halves[0], full.correction, params, params_.max_iterations);
  const auto even = registration::register_mount(lead_map, halves[1], full.correction, params, params_.max_iterations);
  result_.disagreement = odd.correction.inverse() * even.correction;
  result_.unobserved_directions = full.degenerate_directions;
  result_.weakest_eigenvalue = full.eigenvalues(0);
  result_.planar_rms_m = full.planar_rms_m;
  const double dt = result_.disagreement.translation().norm();
  const double dr = so3_log(result_.disagreement.rotation()).norm();
  const bool plausible = full.converged && full.correction.translation().norm() <= params_.max_translation_m &&
                         so3_log(full.correction.rotation()).norm() <= params_.max_rotation_rad;
  // At the deadline a looser agreement is taken: the estimate then still beats a nominal mount that
  // is off by the rig's tolerance.
  const double slack = last ? 3.0 : 1.0;
  const bool agreed = dt <= slack * params_.agree_translation_m && dr <= slack * params_.agree_rotation_rad;
  // A direction the sweeps do not observe yet may become observable further on (the first turn, the
  // first door): wait for it until the deadline, then keep the nominal mount there.
  const bool turned = heading_span_rad(kept_) >= params_.min_heading_span_rad;
  if (plausible && agreed && ((full.degenerate_directions == 0 && turned) || last)) {
    result_.correction = full.correction;
    finish(MountCalibrationState::kCalibrated);
    return true;
  }
  if (last) {
    finish(MountCalibrationState::kRefused);
    return true;
  }
  return false;
}

void LidarMountCalibration::finish(MountCalibrationState state) {
  result_.state = state;
  kept_ = {};
}

}  // namespace armap::odometry
