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

LidarMountCalibration::~LidarMountCalibration() {
  // The runner's thread may still be solving on job_: it must be done before job_ goes.
  if (job_ != nullptr && runner_ != nullptr) runner_->wait();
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
  if (job_ != nullptr) {
    // An attempt is under way: decided on its fixed sweep, no other starts meanwhile.
    return ++sweeps_since_start_ >= params_.decide_after_sweeps && decide_attempt();
  }
  const bool last = elapsed_s >= params_.give_up_s;
  if (elapsed_s < next_attempt_s_ && !last) return false;
  next_attempt_s_ = elapsed_s + params_.attempt_every_s;
  start_attempt(lead_map, registration_params, last);
  return params_.decide_after_sweeps <= 0 && decide_attempt();
}

void LidarMountCalibration::end_of_input(const registration::FeatureMap& lead_map,
                                         const registration::RegistrationParams& params) {
  if (job_ != nullptr && decide_attempt()) return;
  if (!collecting()) return;
  start_attempt(lead_map, params, true);
  decide_attempt();
}

void solve(MountSolveJob& job) {
  job.full = registration::register_mount(job.lead_map, job.kept, Pose3d::identity(), job.params, job.max_iterations);
  std::vector<registration::MountObservation> halves[2];
  for (std::size_t i = 0; i < job.kept.size(); ++i) halves[i % 2].push_back(job.kept[i]);
  job.odd = registration::register_mount(job.lead_map, halves[0], job.full.correction, job.params, job.max_iterations);
  job.even = registration::register_mount(job.lead_map, halves[1], job.full.correction, job.params, job.max_iterations);
}

void LidarMountCalibration::start_attempt(const registration::FeatureMap& lead_map,
                                          const registration::RegistrationParams& registration_params, bool last) {
  job_ = std::make_unique<MountSolveJob>();
  job_->last = last;
  sweeps_since_start_ = 0;
  if (static_cast<int>(kept_.size()) < params_.min_kept_sweeps) return;  // nothing to solve: decided as is
  job_->lead_map = lead_map;
  job_->kept = kept_;
  job_->params = registration_params;
  job_->params.match.max_correspondence_m = params_.max_correspondence_m;
  job_->max_iterations = params_.max_iterations;
  if (runner_ != nullptr) {
    runner_->start(*job_);
  } else {
    solve(*job_);
  }
}

bool LidarMountCalibration::decide_attempt() {
  const std::unique_ptr<MountSolveJob> job = std::move(job_);
  const bool last = job->last;
  if (job->kept.empty()) {  // too few sweeps kept when it started
    if (last) finish(kept_.empty() ? MountCalibrationState::kSkipped : MountCalibrationState::kRefused);
    return last;
  }
  if (runner_ != nullptr) runner_->wait();
  ++result_.attempts;
  const auto& full = job->full;
  result_.disagreement = job->odd.correction.inverse() * job->even.correction;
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
  // first door): wait for it until the deadline, then keep the nominal mount there. (The heading
  // span of the sweeps the solve used.)
  const bool turned = heading_span_rad(job->kept) >= params_.min_heading_span_rad;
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
