#include "armap/odometry/lidar_odometry.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace armap::odometry {
namespace {

constexpr double kGravity = 9.80665;

int count_enabled_lidars(const config::RigConfig& rig, std::uint32_t mask) {
  int n = 0;
  for (std::size_t i = 0; i < rig.lidars.size(); ++i) n += lidar_in_mask(mask, i) ? 1 : 0;
  return n;
}

void transform_all(const Pose3d& T, const std::vector<Eigen::Vector3f>& in, std::vector<Eigen::Vector3f>& out) {
  const Eigen::Matrix3f r = T.rotation_matrix().cast<float>();
  const Eigen::Vector3f t = T.translation().cast<float>();
  out.resize(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) out[i] = r * in[i] + t;
}

// Flags that make a sweep degraded (the others are informational).
constexpr std::uint32_t kDegradingFlags = kFlagNoImu | kFlagLidarMissing | kFlagIncompleteScan | kFlagDegenerate |
                                          kFlagJump | kFlagHighResidual | kFlagNotConverged;

// Mount calibration needs two enabled lidars.
MountCalibrationParams mount_params_for(const config::RigConfig& rig, const OdometryParams& params) {
  MountCalibrationParams p = params.mount_calibration;
  if (count_enabled_lidars(rig, params.lidar_mask) != 2) p.enabled = false;
  return p;
}

}  // namespace

LidarOdometry::LidarOdometry(const config::RigConfig& rig, const OdometryParams& params)
    : rig_(rig),
      params_(params),
      extractor_(params.features),
      map_(params.map),
      registration_(params.registration),
      bias_(params.gyro_bias),
      filter_(params.motion),
      mount_(mount_params_for(rig, params)) {
  for (std::size_t i = 0; i < rig_.lidars.size(); ++i) {
    if (lidar_in_mask(params_.lidar_mask, i)) {
      lead_lidar_ = static_cast<int>(i);
      break;
    }
  }
}

void LidarOdometry::add_imu(const ImuSample& sample) {
  if (!params_.use_imu) return;
  if (imu_.add(sample)) bias_.add(sample);
}

Pose3d LidarOdometry::initial_pose() const {
  // Level the map with gravity: the specific force at rest points up. Yaw stays 0 (the map's x is
  // the operator's first heading); without IMU the map starts in the base frame.
  Eigen::Vector3d accel;
  if (!params_.use_imu || !imu_.mean_accel(500'000, accel) || accel.norm() < 0.5 * kGravity ||
      accel.norm() > 1.5 * kGravity) {
    return Pose3d::identity();
  }
  const Eigen::Quaterniond level = Eigen::Quaterniond::FromTwoVectors(accel.normalized(), Eigen::Vector3d::UnitZ());
  return Pose3d(level.normalized(), Eigen::Vector3d::Zero());
}

LidarOdometry::Prior LidarOdometry::predict(TstUs reference_tst_us) {
  Prior prior;
  const bool imu_covers = params_.use_imu && imu_.covers(filter_.tst_us(), reference_tst_us);
  // Without the IMU the rotation is extrapolated at the rate the last sweeps turned at.
  if (!imu_covers) filter_.set_rate_base(rate_rad_s_);
  prior.from_imu = filter_.predict(imu_covers ? &imu_ : nullptr, reference_tst_us);
  prior.T_map_base = filter_.pose();
  prior.delta_rotation = last_T_map_base_.rotation().conjugate() * prior.T_map_base.rotation();
  prior.registration_prior.mean = prior.T_map_base;
  prior.registration_prior.information = filter_.pose_covariance().inverse();
  return prior;
}

Eigen::Matrix<double, 6, 6> LidarOdometry::scan_information(const registration::RegistrationResult& r) const {
  const double s = params_.registration.match_sigma_m;
  return r.information / (s * s);
}

registration::RegistrationResult LidarOdometry::register_sweep(const Prior& prior, const Pose3d& initial) {
  return registration_.align(map_, edges_base_, planars_base_, initial, &prior.registration_prior);
}

SweepMotion LidarOdometry::motion_over(const Sweep& sweep, const Prior& prior, const Eigen::Vector3d& velocity_ref,
                                       bool& imu_used) const {
  if (!params_.deskew) {
    imu_used = prior.from_imu;
    return SweepMotion::constant(Eigen::Vector3d::Zero(), sweep.begin_tst_us, sweep.end_tst_us, sweep.reference_tst_us,
                                 Eigen::Vector3d::Zero());
  }
  if (params_.use_imu && imu_.covers(sweep.begin_tst_us, sweep.end_tst_us)) {
    imu_used = true;
    return SweepMotion::from_imu(imu_, filter_.gyro_bias(), sweep.begin_tst_us, sweep.end_tst_us,
                                 sweep.reference_tst_us, velocity_ref);
  }
  imu_used = false;
  return SweepMotion::constant(prior.delta_rotation.conjugate() * rate_rad_s_, sweep.begin_tst_us, sweep.end_tst_us,
                               sweep.reference_tst_us, velocity_ref);
}

void LidarOdometry::extract_features(const Sweep& sweep, OdometryResult& out) {
  out.features = {};
  if (scan_features_.size() < sweep.scans.size()) scan_features_.resize(sweep.scans.size());
  for (std::size_t i = 0; i < sweep.scans.size(); ++i) {
    // Features on the raw rotation in its lidar frame: neighbours on a ring are 55 µs apart, so
    // the sweep's motion does not change c1, c2 or the filters; only the chosen points are moved.
    extractor_.extract(sweep.scans[i], scan_features_[i]);
    out.features += scan_features_[i].counts;
  }
  notify(Stage::kFeatures);
}

void LidarOdometry::deskew_features(const Sweep& sweep, const SweepMotion& motion) {
  edges_base_.clear();
  planars_base_.clear();
  other_edges_base_.clear();
  other_planars_base_.clear();
  // While the other lidar's mount is being calibrated, only the lead lidar registers and builds the
  // map; the other's features are kept apart for the calibration.
  const bool lead_only = mount_.collecting();
  for (std::size_t i = 0; i < sweep.scans.size(); ++i) {
    const Scan& scan = sweep.scans[i];
    const auto& T_base_lidar = rig_.lidars[scan.lidar_id].T_base_lidar;
    const bool apart = lead_only && scan.lidar_id != lead_lidar_;
    auto& edges = apart ? other_edges_base_ : edges_base_;
    auto& planars = apart ? other_planars_base_ : planars_base_;
    motion.deskew(scan_features_[i].edges, scan.stamp_tst_us, T_base_lidar, scratch_);
    edges.insert(edges.end(), scratch_.begin(), scratch_.end());
    motion.deskew(scan_features_[i].planars, scan.stamp_tst_us, T_base_lidar, scratch_);
    planars.insert(planars.end(), scratch_.begin(), scratch_.end());
  }
  notify(Stage::kDeskew);
}

void LidarOdometry::end_of_input() { mount_.end_of_input(map_, params_.registration); }

void LidarOdometry::calibrate_mount(const Sweep& sweep, OdometryResult& out) {
  if (!mount_.collecting()) return;
  if (first_stamp_tst_us_ == 0) first_stamp_tst_us_ = sweep.reference_tst_us;
  int other = -1;
  for (const Scan& s : sweep.scans) {
    if (s.lidar_id == lead_lidar_) continue;
    if (other >= 0 && other != s.lidar_id) return;  // one other lidar only (the rig has two)
    other = s.lidar_id;
  }
  if (other >= 0) other_lidar_ = other;
  const double elapsed_s = tst_to_seconds(sweep.reference_tst_us - first_stamp_tst_us_);
  // A sweep the lead lidar registered with confidence (a missing IMU is no reason to doubt it).
  constexpr std::uint32_t kDoubtful = kFlagFirstSweep | kFlagJump | kFlagHighResidual | kFlagNotConverged |
                                      kFlagFewMatches | kFlagIncompleteScan;
  const bool tracked = out.health != Health::kLost && (out.flags & kDoubtful) == 0;
  if (!mount_.add_sweep(elapsed_s, tracked, out.T_map_base, map_, other_edges_base_, other_planars_base_,
                        params_.registration)) {
    return;
  }
  if (mount_.result().state == MountCalibrationState::kCalibrated && other_lidar_ >= 0) {
    auto& T = rig_.lidars[static_cast<std::size_t>(other_lidar_)].T_base_lidar;
    T = mount_.result().correction * T;
  }
  out.flags |= kFlagMountCalibrated;
}

void LidarOdometry::deskew_scan(const Sweep& sweep, const SweepMotion& motion, OdometryResult& out) {
  out.deskewed.points.clear();
  for (const Scan& scan : sweep.scans) {
    motion.deskew_points(scan.points, scan.stamp_tst_us, rig_.lidars[scan.lidar_id].T_base_lidar, deskew_scratch_);
    out.deskewed.points.insert(out.deskewed.points.end(), deskew_scratch_.begin(), deskew_scratch_.end());
  }
  notify(Stage::kDeskew);
}

void LidarOdometry::judge(const Prior& prior, int enabled_lidars, OdometryResult& out) {
  const auto& reg = out.registration;
  const int matches = reg.edge_matches + reg.planar_matches;
  if (out.lidars < enabled_lidars) out.flags |= kFlagLidarMissing;
  if (reg.degenerate) out.flags |= kFlagDegenerate;
  if (!reg.converged) out.flags |= kFlagNotConverged;
  if (matches < params_.health.min_matches) out.flags |= kFlagFewMatches;
  if (reg.planar_rms_m > params_.health.max_planar_rms_m || reg.inlier_fraction < params_.health.min_inlier_fraction) {
    out.flags |= kFlagHighResidual;
  }
  const Pose3d correction = prior.T_map_base.inverse() * reg.T_map_base;
  const double jump_m = correction.translation().norm();
  const double jump_rad = so3_log(correction.rotation()).norm();
  const bool jump = jump_m > params_.health.jump_translation_m || jump_rad > params_.health.jump_rotation_rad;
  const bool wild = jump_m > 2 * params_.health.jump_translation_m || jump_rad > 2 * params_.health.jump_rotation_rad;
  if (jump) out.flags |= kFlagJump;

  const bool rejected = !pose_finite(reg.T_map_base) || (out.flags & kFlagFewMatches) != 0 || wild ||
                        ((out.flags & kFlagHighResidual) != 0 && jump);
  if (rejected) {
    out.health = Health::kLost;
    out.T_map_base = prior.T_map_base;
    return;
  }
  out.T_map_base = reg.T_map_base;
  out.health = (out.flags & kDegradingFlags) != 0 ? Health::kDegraded : Health::kTracking;
}

void LidarOdometry::update_map(const Pose3d& T_map_base) {
  transform_all(T_map_base, edges_base_, edges_map_);
  transform_all(T_map_base, planars_base_, planars_map_);
  if (params_.registration.match.wall_sides) {
    const Eigen::Vector3f sensor = T_map_base.translation().cast<float>();
    map_.insert(FeatureKind::kEdge, edges_map_, sensor);
    map_.insert(FeatureKind::kPlanar, planars_map_, sensor);
  } else {
    map_.insert(FeatureKind::kEdge, edges_map_);
    map_.insert(FeatureKind::kPlanar, planars_map_);
  }
  map_.crop(T_map_base.translation());
}

void LidarOdometry::process(const Sweep& sweep, OdometryResult& out) {
  out = OdometryResult{};
  out.stamp_tst_us = sweep.reference_tst_us;
  out.deskewed.stamp_tst_us = sweep.reference_tst_us;
  out.deskewed.frame = ScanFrame::kBase;
  out.deskewed.lidar_id = sweep.scans.empty() ? 0 : sweep.scans.front().lidar_id;
  out.deskewed.complete = true;
  for (const Scan& s : sweep.scans) {
    if (!s.complete || s.lost_packets > 0) out.flags |= kFlagIncompleteScan;
    out.deskewed.packets += s.packets;
    out.deskewed.lost_packets += s.lost_packets;
    out.deskewed.complete = out.deskewed.complete && s.complete;
  }
  out.lidars = static_cast<int>(sweep.scans.size());
  const int enabled = count_enabled_lidars(rig_, params_.lidar_mask);
  imu_.prune(sweep.begin_tst_us);

  Prior prior;
  if (initialised_) {
    prior = predict(sweep.reference_tst_us);
  } else {
    prior.T_map_base = initial_pose();
    filter_.initialise(prior.T_map_base, sweep.reference_tst_us);
  }
  bool imu_used = false;
  SweepMotion motion = motion_over(sweep, prior, filter_.velocity_base(), imu_used);
  if (!imu_used) out.flags |= kFlagNoImu;
  extract_features(sweep, out);
  deskew_features(sweep, motion);

  if (!initialised_ || map_.empty()) {
    out.flags |= kFlagFirstSweep;
    out.T_map_base = prior.T_map_base;
    if (out.lidars < enabled) out.flags |= kFlagLidarMissing;
    out.health = (out.flags & kDegradingFlags) != 0 ? Health::kDegraded : Health::kTracking;
    update_map(out.T_map_base);
    notify(Stage::kMapUpdate);
  } else {
    out.registration = register_sweep(prior, prior.T_map_base);
    notify(Stage::kRegistration);
    // The sweep was de-skewed with the predicted velocity. When the registration says this sweep
    // moved differently (the operator sped up, slowed down, stepped), de-skew again with the
    // velocity it implies and refine from there: the skew of a 0.1 s rotation is velocity x 50 ms
    // at its ends, so 0.3 m/s of change (the threshold, odometry_params.hpp) is 15 mm.
    const Eigen::Vector3d predicted = filter_.velocity_base();
    MotionFilter tentative = filter_;
    if (pose_finite(out.registration.T_map_base)) {
      tentative.update(out.registration.T_map_base, scan_information(out.registration));
    }
    const Eigen::Vector3d velocity =
        out.registration.T_map_base.rotation().conjugate() * tentative.velocity_map();
    if (params_.deskew && out.registration.converged && velocity.allFinite() &&
        (velocity - predicted).norm() > params_.redeskew_velocity_change_m_s) {
      motion = motion_over(sweep, prior, velocity, imu_used);
      deskew_features(sweep, motion);
      out.registration = register_sweep(prior, out.registration.T_map_base);
      notify(Stage::kRegistration);
      out.redeskewed = true;
    }
    judge(prior, enabled, out);
    if (out.health != Health::kLost) {
      // Not re-registered: the tentative filter already holds the update with this registration
      // (a kept pose is finite, so it was made).
      if (out.redeskewed) {
        filter_.update(out.T_map_base, scan_information(out.registration));
      } else {
        filter_ = tentative;
      }
    }
    if (out.health == Health::kLost) {
      if (++lost_in_row_ >= params_.health.lost_sweeps_before_reset) {
        // A long lost stretch means the local map no longer matches what the lidars see (a door
        // passed, a blocked view): restart it at the predicted pose rather than never recovering.
        map_ = registration::FeatureMap(params_.map);
        update_map(out.T_map_base);
        out.flags |= kFlagMapReset;
        lost_in_row_ = 0;
      }
    } else {
      lost_in_row_ = 0;
      update_map(out.T_map_base);
    }
    notify(Stage::kMapUpdate);
  }

  deskew_scan(sweep, motion, out);

  // Motion estimate for the next prior and de-skew.
  bool still = false;
  if (initialised_) {
    const double dt_s = tst_to_seconds(sweep.reference_tst_us - last_stamp_tst_us_);
    if (dt_s > 1e-3) {
      const Pose3d delta = last_T_map_base_.inverse() * out.T_map_base;
      rate_rad_s_ = so3_log(delta.rotation()) / dt_s;
      if (!imu_used) {
        // The filter's velocity needs the accelerometer; without it the registration's
        // displacement is the velocity (constant-velocity model), as sure as a walk's 0.1 s.
        const Eigen::Vector3d v_map = out.T_map_base.rotation() * (delta.translation() / dt_s);
        filter_.set_velocity(v_map, params_.motion.walk_accel_m_s2_sqrt_hz * std::sqrt(dt_s));
      }
      still = delta.translation().norm() < params_.health.still_translation_m &&
              so3_log(delta.rotation()).norm() < params_.health.still_rotation_rad;
      bias_.set_lidar_still(still);
    }
  }
  calibrate_mount(sweep, out);
  if (bias_.standing_still()) out.flags |= kFlagStandingStill;
  initialised_ = true;
  last_stamp_tst_us_ = sweep.reference_tst_us;
  last_T_map_base_ = out.T_map_base;
  out.velocity_m_s = filter_.velocity_base();
  out.gyro_bias_rad_s = filter_.gyro_bias();
  out.map_edges = map_.count(FeatureKind::kEdge);
  out.map_planars = map_.count(FeatureKind::kPlanar);
}

const char* to_string(Health health) {
  switch (health) {
    case Health::kTracking:
      return "tracking";
    case Health::kDegraded:
      return "degraded";
    case Health::kLost:
      return "lost";
  }
  return "?";
}

std::string describe_flags(std::uint32_t flags) {
  static constexpr const char* kNames[] = {"no_imu",    "lidar_missing", "incomplete_scan", "degenerate",
                                           "jump",      "few_matches",   "high_residual",   "not_converged",
                                           "map_reset", "first_sweep",   "standing_still",  "mount_calibrated"};
  std::string s;
  for (std::size_t bit = 0; bit < std::size(kNames); ++bit) {
    if ((flags >> bit) & 1u) {
      if (!s.empty()) s += ',';
      s += kNames[bit];
    }
  }
  return s;
}

}  // namespace armap::odometry
