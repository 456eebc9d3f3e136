#include "armap/odometry/motion_filter.hpp"

#include <algorithm>

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace armap::odometry {
namespace {

// Blocks of the error state.
constexpr int kRot = 0, kPos = 3, kVel = 6, kGyroBias = 9, kAccelBias = 12;

struct ImuValues {
  Eigen::Vector3d gyro, accel;
};

// The samples linearly interpolated at t (clamped to the first/last sample).
ImuValues interpolate(const std::deque<ImuSample>& samples, TstUs t) {
  auto it = std::upper_bound(samples.begin(), samples.end(), t,
                             [](TstUs x, const ImuSample& s) { return x < s.tst_us; });
  if (it == samples.begin()) return {samples.front().gyro_rad_s, samples.front().accel_m_s2};
  if (it == samples.end()) return {samples.back().gyro_rad_s, samples.back().accel_m_s2};
  const ImuSample& b = *it;
  const ImuSample& a = *(it - 1);
  const double u = static_cast<double>(t - a.tst_us) / static_cast<double>(b.tst_us - a.tst_us);
  return {a.gyro_rad_s + u * (b.gyro_rad_s - a.gyro_rad_s), a.accel_m_s2 + u * (b.accel_m_s2 - a.accel_m_s2)};
}

}  // namespace

MotionFilter::MotionFilter(const MotionFilterParams& params) : params_(params) {}

void MotionFilter::initialise(const Pose3d& T_map_base, TstUs tst_us) {
  T_map_base_ = T_map_base;
  tst_us_ = tst_us;
  v_map_.setZero();
  b_g_.setZero();
  b_a_.setZero();
  rate_base_.setZero();
  P_.setZero();
  const auto sq = [](double x) { return x * x; };
  P_.diagonal().segment<2>(kRot).setConstant(sq(params_.initial_tilt_rad));
  P_(kRot + 2, kRot + 2) = sq(params_.initial_yaw_rad);
  P_.diagonal().segment<3>(kPos).setConstant(1e-8);  // the map's origin is the first pose
  P_.diagonal().segment<3>(kVel).setConstant(sq(params_.initial_velocity_m_s));
  P_.diagonal().segment<3>(kGyroBias).setConstant(sq(params_.initial_gyro_bias_rad_s));
  P_.diagonal().segment<3>(kAccelBias).setConstant(sq(params_.initial_accel_bias_m_s2));
  initialised_ = true;
}

bool MotionFilter::predict(const ImuBuffer* imu, TstUs to_tst_us) {
  if (!initialised_ || to_tst_us <= tst_us_) return imu != nullptr && imu->covers(to_tst_us, to_tst_us);
  if (imu == nullptr || !imu->covers(tst_us_, to_tst_us)) {
    step_constant(tst_to_seconds(to_tst_us - tst_us_));
    tst_us_ = to_tst_us;
    return false;
  }
  // Pieces between consecutive sample stamps, each integrated at its midpoint.
  const auto& samples = imu->samples();
  TstUs t = tst_us_;
  auto next = std::upper_bound(samples.begin(), samples.end(), t,
                               [](TstUs x, const ImuSample& s) { return x < s.tst_us; });
  while (t < to_tst_us) {
    const TstUs end = (next != samples.end() && next->tst_us < to_tst_us) ? next->tst_us : to_tst_us;
    const ImuValues mid = interpolate(samples, t + (end - t) / 2);
    step_imu(mid.gyro, mid.accel, tst_to_seconds(end - t));
    t = end;
    if (next != samples.end() && next->tst_us <= t) ++next;
  }
  rate_base_ = interpolate(samples, to_tst_us).gyro - b_g_;
  tst_us_ = to_tst_us;
  return true;
}

void MotionFilter::step_imu(const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel, double dt_s) {
  const Eigen::Vector3d w = gyro - b_g_;
  const Eigen::Vector3d f = accel - b_a_;
  const Eigen::Matrix3d R = T_map_base_.rotation_matrix();
  const Eigen::Quaterniond half = T_map_base_.rotation() * so3_exp(0.5 * dt_s * w);
  const Eigen::Vector3d a_map = half * f + Eigen::Vector3d(0.0, 0.0, -params_.gravity_m_s2);
  const Eigen::Vector3d p = T_map_base_.translation() + v_map_ * dt_s + 0.5 * dt_s * dt_s * a_map;
  v_map_ += a_map * dt_s;
  T_map_base_ = Pose3d((T_map_base_.rotation() * so3_exp(dt_s * w)).normalized(), p);

  // Error dynamics (global rotation error): dtheta' = -R dbg, dv' = -[R f]x dtheta - R dba, dp' = dv.
  Matrix15d F = Matrix15d::Identity();
  F.block<3, 3>(kRot, kGyroBias) = -R * dt_s;
  F.block<3, 3>(kPos, kVel) = Eigen::Matrix3d::Identity() * dt_s;
  F.block<3, 3>(kVel, kRot) = -so3_hat(R * f) * dt_s;
  F.block<3, 3>(kVel, kAccelBias) = -R * dt_s;
  const auto sq = [](double x) { return x * x; };
  Vector15d q = Vector15d::Zero();
  q.segment<3>(kRot).setConstant(sq(params_.gyro_noise_rad_s_sqrt_hz) * dt_s);
  q.segment<3>(kVel).setConstant(sq(params_.accel_noise_m_s2_sqrt_hz) * dt_s);
  q.segment<3>(kGyroBias).setConstant(sq(params_.gyro_bias_walk_rad_s2_sqrt_hz) * dt_s);
  q.segment<3>(kAccelBias).setConstant(sq(params_.accel_bias_walk_m_s3_sqrt_hz) * dt_s);
  P_ = F * P_ * F.transpose();
  P_.diagonal() += q;
}

void MotionFilter::step_constant(double dt_s) {
  // Without accelerometer and gyro the biases drop out and a tilt no longer drives the velocity:
  // the correlations the IMU model built (velocity with rotation through gravity, pose with the
  // biases) would otherwise turn every rotation correction into a velocity change.
  P_.block<3, 3>(kVel, kRot).setZero();
  P_.block<3, 3>(kRot, kVel).setZero();
  P_.block<9, 6>(kRot, kGyroBias).setZero();
  P_.block<6, 9>(kGyroBias, kRot).setZero();
  // A walker keeps their speed in their own frame while turning: the velocity turns with base.
  const Eigen::Quaterniond turned = (T_map_base_.rotation() * so3_exp(dt_s * rate_base_)).normalized();
  const Eigen::Vector3d v_turned = turned * (T_map_base_.rotation().conjugate() * v_map_);
  const Eigen::Vector3d p = T_map_base_.translation() + 0.5 * (v_map_ + v_turned) * dt_s;
  T_map_base_ = Pose3d(turned, p);
  v_map_ = v_turned;
  Matrix15d F = Matrix15d::Identity();
  F.block<3, 3>(kPos, kVel) = Eigen::Matrix3d::Identity() * dt_s;
  const auto sq = [](double x) { return x * x; };
  Vector15d q = Vector15d::Zero();
  // The rate is not a state here: its random walk shows up as rotation noise growing with dt^3.
  q.segment<3>(kRot).setConstant(sq(params_.walk_angular_accel_rad_s2_sqrt_hz) * dt_s * dt_s * dt_s / 3.0);
  q.segment<3>(kPos).setConstant(sq(params_.walk_accel_m_s2_sqrt_hz) * dt_s * dt_s * dt_s / 3.0);
  q.segment<3>(kVel).setConstant(sq(params_.walk_accel_m_s2_sqrt_hz) * dt_s);
  P_ = F * P_ * F.transpose();
  P_.diagonal() += q;
}

void MotionFilter::set_velocity(const Eigen::Vector3d& v_map, double sigma_m_s) {
  v_map_ = v_map;
  P_.block<3, 15>(kVel, 0).setZero();
  P_.block<15, 3>(0, kVel).setZero();
  P_.block<3, 3>(kVel, kVel) = Eigen::Matrix3d::Identity() * sigma_m_s * sigma_m_s;
}

void MotionFilter::update(const Pose3d& T_posterior, const Matrix6d& lidar_information) {
  // The registration solved for the pose with this filter's pose prior included, so its answer is
  // the pose block of the posterior mean; the rest of the state follows through the prior's
  // correlations (x_o | x_p is Gaussian with mean x_o + P_op P_pp^-1 (x_p - prior)).
  Vector6d d_pose;
  d_pose.head<3>() = so3_log(T_posterior.rotation() * T_map_base_.rotation().conjugate());
  d_pose.tail<3>() = T_posterior.translation() - T_map_base_.translation();
  const Matrix6d P_pp = P_.topLeftCorner<6, 6>();
  const Eigen::LDLT<Matrix6d> P_pp_ldlt(P_pp);
  const Eigen::Matrix<double, 9, 1> d_other = P_.bottomLeftCorner<9, 6>() * P_pp_ldlt.solve(d_pose);

  // Covariance, Woodbury form so a degenerate (singular) lidar information is fine:
  // P+ = P - P E (I + L P_pp)^-1 L E^T P, E = [I6; 0].
  const Matrix6d S = Matrix6d::Identity() + lidar_information * P_pp;
  const Eigen::Matrix<double, 15, 6> PE = P_.leftCols<6>();
  P_ -= PE * S.partialPivLu().solve(lidar_information * PE.transpose());
  P_ = 0.5 * (P_ + P_.transpose());

  T_map_base_ = T_posterior;
  v_map_ += d_other.segment<3>(kVel - 6);
  b_g_ += d_other.segment<3>(kGyroBias - 6);
  b_a_ += d_other.segment<3>(kAccelBias - 6);
}

}  // namespace armap::odometry
