#include "armap/odometry/sweep_motion.hpp"

#include <algorithm>
#include <cmath>

namespace armap::odometry {
namespace {

std::size_t table_size(TstUs begin_tst_us, TstUs end_tst_us, TstUs step_us) {
  const TstUs span = std::max<TstUs>(end_tst_us - begin_tst_us, 0);
  return static_cast<std::size_t>(span / step_us) + 2;
}

}  // namespace

SweepMotion SweepMotion::from_imu(const ImuBuffer& imu, const Eigen::Vector3d& gyro_bias, TstUs begin_tst_us,
                                  TstUs end_tst_us, TstUs reference_tst_us, const Eigen::Vector3d& velocity_ref_m_s) {
  SweepMotion m;
  m.begin_tst_us_ = begin_tst_us;
  m.reference_tst_us_ = reference_tst_us;
  m.table_.resize(table_size(begin_tst_us, end_tst_us, kStepUs));
  // R_ref_begin once, then step forward: one integration over the sweep instead of one per entry.
  Eigen::Quaterniond q = imu.rotation_between(reference_tst_us, begin_tst_us, gyro_bias);
  TstUs t = begin_tst_us;
  for (std::size_t i = 0; i < m.table_.size(); ++i) {
    m.table_[i].rotation = q.toRotationMatrix().cast<float>();
    q = (q * imu.rotation_between(t, t + kStepUs, gyro_bias)).normalized();
    t += kStepUs;
  }
  m.fill_translation(velocity_ref_m_s);
  return m;
}

SweepMotion SweepMotion::constant(const Eigen::Vector3d& rate_ref_rad_s, TstUs begin_tst_us, TstUs end_tst_us,
                                  TstUs reference_tst_us, const Eigen::Vector3d& velocity_ref_m_s) {
  SweepMotion m;
  m.begin_tst_us_ = begin_tst_us;
  m.reference_tst_us_ = reference_tst_us;
  m.table_.resize(table_size(begin_tst_us, end_tst_us, kStepUs));
  for (std::size_t i = 0; i < m.table_.size(); ++i) {
    const double dt_s = tst_to_seconds(begin_tst_us + static_cast<TstUs>(i) * kStepUs - reference_tst_us);
    m.table_[i].rotation = so3_exp(rate_ref_rad_s * dt_s).toRotationMatrix().cast<float>();
  }
  m.fill_translation(velocity_ref_m_s);
  return m;
}

void SweepMotion::fill_translation(const Eigen::Vector3d& velocity_ref_m_s) {
  for (std::size_t i = 0; i < table_.size(); ++i) {
    const double dt_s = tst_to_seconds(begin_tst_us_ + static_cast<TstUs>(i) * kStepUs - reference_tst_us_);
    table_[i].translation = (velocity_ref_m_s * dt_s).cast<float>();
  }
}

void SweepMotion::lookup(std::int64_t t_ns, Eigen::Matrix3f& rotation, Eigen::Vector3f& translation) const {
  if (table_.empty()) {
    rotation.setIdentity();
    translation.setZero();
    return;
  }
  const double x = static_cast<double>(t_ns - begin_tst_us_ * 1000) / static_cast<double>(kStepUs * 1000);
  const double last = static_cast<double>(table_.size() - 1);
  const double clamped = std::clamp(x, 0.0, last);
  const auto i = std::min(static_cast<std::size_t>(clamped), table_.size() - 1);
  const std::size_t j = std::min(i + 1, table_.size() - 1);
  const auto s = static_cast<float>(clamped - static_cast<double>(i));
  rotation = table_[i].rotation + s * (table_[j].rotation - table_[i].rotation);
  translation = table_[i].translation + s * (table_[j].translation - table_[i].translation);
}

Pose3d SweepMotion::at(std::int64_t t_ns) const {
  Eigen::Matrix3f r;
  Eigen::Vector3f t;
  lookup(t_ns, r, t);
  return Pose3d(Eigen::Quaterniond(r.cast<double>()).normalized(), t.cast<double>());
}

void SweepMotion::deskew(std::span<const LidarPoint> points, TstUs stamp_tst_us, const Pose3d& T_base_lidar,
                         std::vector<Eigen::Vector3f>& out) const {
  out.clear();
  out.reserve(points.size());
  const Eigen::Matrix3f r_bl = T_base_lidar.rotation_matrix().cast<float>();
  const Eigen::Vector3f t_bl = T_base_lidar.translation().cast<float>();
  const std::int64_t stamp_ns = stamp_tst_us * 1000;
  Eigen::Matrix3f r;
  Eigen::Vector3f t;
  for (const LidarPoint& p : points) {
    const Eigen::Vector3f pl(p.x, p.y, p.z);
    if (!pl.allFinite()) continue;
    lookup(stamp_ns + p.dt_ns, r, t);
    out.push_back(r * (r_bl * pl + t_bl) + t);
  }
}

void SweepMotion::deskew_points(std::span<const LidarPoint> points, TstUs stamp_tst_us, const Pose3d& T_base_lidar,
                                std::vector<LidarPoint>& out) const {
  out.clear();
  out.reserve(points.size());
  const Eigen::Matrix3f r_bl = T_base_lidar.rotation_matrix().cast<float>();
  const Eigen::Vector3f t_bl = T_base_lidar.translation().cast<float>();
  const std::int64_t stamp_ns = stamp_tst_us * 1000;
  const std::int64_t reference_ns = reference_tst_us_ * 1000;
  Eigen::Matrix3f r;
  Eigen::Vector3f t;
  for (const LidarPoint& p : points) {
    const Eigen::Vector3f pl(p.x, p.y, p.z);
    if (!pl.allFinite()) continue;
    const std::int64_t t_ns = stamp_ns + p.dt_ns;
    lookup(t_ns, r, t);
    const Eigen::Vector3f q = r * (r_bl * pl + t_bl) + t;
    LidarPoint o = p;
    o.x = q.x();
    o.y = q.y();
    o.z = q.z();
    o.dt_ns = static_cast<std::int32_t>(std::clamp<std::int64_t>(t_ns - reference_ns, INT32_MIN, INT32_MAX));
    out.push_back(o);
  }
}

}  // namespace armap::odometry
