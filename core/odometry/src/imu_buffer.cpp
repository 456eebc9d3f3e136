#include "armap/odometry/imu_buffer.hpp"

#include <algorithm>
#include <cmath>

#include "armap/types/pose.hpp"

namespace armap::odometry {

ImuBuffer::ImuBuffer(TstUs keep_us, TstUs max_gap_us) : keep_us_(keep_us), max_gap_us_(max_gap_us) {}

bool ImuBuffer::add(const ImuSample& sample) {
  if (!sample.gyro_rad_s.allFinite() || !sample.accel_m_s2.allFinite()) {
    ++counters_.non_finite;
    return false;
  }
  if (!samples_.empty() && sample.tst_us <= samples_.back().tst_us) {
    ++counters_.out_of_order;
    return false;
  }
  if (!samples_.empty() && sample.tst_us - samples_.back().tst_us > max_gap_us_) ++counters_.gaps;
  samples_.push_back(sample);
  ++counters_.accepted;
  return true;
}

void ImuBuffer::prune(TstUs now_tst_us) {
  // Keep one sample before the window so an integral starting at the window's edge has a left end.
  while (samples_.size() > 2 && samples_[1].tst_us < now_tst_us - keep_us_) samples_.pop_front();
}

std::size_t ImuBuffer::index_at_or_before(TstUs t_us) const {
  auto it = std::upper_bound(samples_.begin(), samples_.end(), t_us,
                             [](TstUs t, const ImuSample& s) { return t < s.tst_us; });
  if (it == samples_.begin()) return 0;
  return static_cast<std::size_t>(it - samples_.begin()) - 1;
}

bool ImuBuffer::covers(TstUs from_tst_us, TstUs to_tst_us) const {
  if (samples_.size() < 2) return false;
  if (from_tst_us > to_tst_us) std::swap(from_tst_us, to_tst_us);
  if (samples_.front().tst_us > from_tst_us || samples_.back().tst_us < to_tst_us) return false;
  for (std::size_t i = index_at_or_before(from_tst_us); i + 1 < samples_.size(); ++i) {
    if (samples_[i].tst_us >= to_tst_us) break;
    if (samples_[i + 1].tst_us - samples_[i].tst_us > max_gap_us_) return false;
  }
  return true;
}

Eigen::Vector3d ImuBuffer::rate_at(std::size_t i, TstUs t_us) const {
  const ImuSample& a = samples_[i];
  if (i + 1 >= samples_.size() || t_us <= a.tst_us) return a.gyro_rad_s;
  const ImuSample& b = samples_[i + 1];
  const double s = static_cast<double>(t_us - a.tst_us) / static_cast<double>(b.tst_us - a.tst_us);
  return a.gyro_rad_s + std::clamp(s, 0.0, 1.0) * (b.gyro_rad_s - a.gyro_rad_s);
}

Eigen::Quaterniond ImuBuffer::rotation_between(TstUs from_tst_us, TstUs to_tst_us,
                                               const Eigen::Vector3d& gyro_bias) const {
  if (samples_.empty() || from_tst_us == to_tst_us) return Eigen::Quaterniond::Identity();
  const bool backwards = to_tst_us < from_tst_us;
  const TstUs t0 = backwards ? to_tst_us : from_tst_us;
  const TstUs t1 = backwards ? from_tst_us : to_tst_us;
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  std::size_t i = index_at_or_before(t0);
  TstUs t = t0;
  while (t < t1) {
    TstUs piece_end = t1;
    if (i + 1 < samples_.size() && samples_[i + 1].tst_us < t1 && samples_[i + 1].tst_us > t) {
      piece_end = samples_[i + 1].tst_us;
    }
    const double dt_s = tst_to_seconds(piece_end - t);
    const Eigen::Vector3d w = 0.5 * (rate_at(i, t) + rate_at(i, piece_end)) - gyro_bias;
    q = q * so3_exp(w * dt_s);
    t = piece_end;
    if (i + 1 < samples_.size() && samples_[i + 1].tst_us <= t) ++i;
  }
  q.normalize();
  return backwards ? q.conjugate() : q;
}

Eigen::Vector3d ImuBuffer::mean_rate(TstUs from_tst_us, TstUs to_tst_us, const Eigen::Vector3d& gyro_bias) const {
  if (to_tst_us <= from_tst_us) return Eigen::Vector3d::Zero();
  const Eigen::Quaterniond q = rotation_between(from_tst_us, to_tst_us, gyro_bias);
  return so3_log(q) / (tst_to_seconds(to_tst_us - from_tst_us));
}

bool ImuBuffer::mean_accel(TstUs span_us, Eigen::Vector3d& out) const {
  if (samples_.empty()) return false;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (auto it = samples_.rbegin(); it != samples_.rend(); ++it) {
    if (it->tst_us < samples_.back().tst_us - span_us) break;
    sum += it->accel_m_s2;
    ++n;
  }
  if (n == 0) return false;
  out = sum / n;
  return true;
}

}  // namespace armap::odometry
