#include "armap/odometry/gyro_bias_estimator.hpp"

#include <algorithm>
#include <cmath>

namespace armap::odometry {

GyroBiasEstimator::GyroBiasEstimator(const GyroBiasParams& params) : params_(params) {}

void GyroBiasEstimator::add(const ImuSample& sample) {
  if (!sample.gyro_rad_s.allFinite() || !sample.accel_m_s2.allFinite()) return;
  if (!window_.empty() && sample.tst_us <= window_.back().tst_us) return;
  window_.push_back(sample);
  const auto window_us = static_cast<TstUs>(params_.window_s * 1e6);
  while (!window_.empty() && window_.front().tst_us < sample.tst_us - window_us) window_.pop_front();
  // Evaluate once per full window, so consecutive decisions use disjoint samples.
  if (window_.back().tst_us - window_.front().tst_us >= window_us - 20'000) {
    evaluate_window();
    window_.clear();
  }
}

void GyroBiasEstimator::evaluate_window() {
  const double n = static_cast<double>(window_.size());
  if (n < 10) return;
  Eigen::Vector3d mean_w = Eigen::Vector3d::Zero(), mean_a = Eigen::Vector3d::Zero();
  for (const ImuSample& s : window_) {
    mean_w += s.gyro_rad_s;
    mean_a += s.accel_m_s2;
  }
  mean_w /= n;
  mean_a /= n;
  double var_w = 0, var_a = 0;
  for (const ImuSample& s : window_) {
    var_w += (s.gyro_rad_s - mean_w).squaredNorm();
    var_a += (s.accel_m_s2 - mean_a).squaredNorm();
  }
  // Per-axis standard deviations (the sums cover three axes).
  const double std_w = std::sqrt(var_w / (3.0 * n));
  const double std_a = std::sqrt(var_a / (3.0 * n));
  still_ = std_w < params_.max_rate_std_rad_s && std_a < params_.max_accel_std_m_s2 && lidar_still_ &&
           mean_w.norm() < params_.max_bias_rad_s;
  if (!still_) return;
  ++updates_;
  // Running mean over still windows, capped so the estimate keeps following the in-run drift.
  const double weight = 1.0 / static_cast<double>(std::min<std::uint64_t>(updates_, 30));
  bias_ += weight * (mean_w - bias_);
}

}  // namespace armap::odometry
