#include "armap/clock/host_tst_model.hpp"

#include <cmath>
#include <stdexcept>

namespace armap::clock {

HostTstModel::HostTstModel(const HostTstModelParams& params) : params_(params) {
  if (!(params_.bucket_s > 0) || !(params_.step_us > 0) || params_.steps_to_reset < 1 ||
      params_.steps_to_reset > static_cast<int>(pending_.size()) || params_.min_buckets_for_drift < 2) {
    throw std::invalid_argument("HostTstModelParams: bucket_s and step_us > 0, steps_to_reset 1..8, "
                                "min_buckets_for_drift >= 2");
  }
}

void HostTstModel::add(HostNs host_ns, TstUs tst_us) {
  ++stats_.frames;
  if (!have_origin_) {
    t0_us_ = tst_us;
    have_origin_ = true;
  }
  const double t_s = static_cast<double>(tst_us - t0_us_) * 1e-6;
  const auto index = static_cast<std::int64_t>(std::floor(t_s / params_.bucket_s));
  if (index < bucket_index_) {  // a frame of a second already closed (TST went back)
    ++stats_.rejected;
    return;
  }
  if (index > bucket_index_) {
    if (bucket_open_) close_bucket();
    bucket_index_ = index;
    bucket_open_ = false;
  }
  // host - TST in integer ns first: both are ~1.8e18 ns since the epoch, their difference is small.
  const double y_us = static_cast<double>(host_ns - tst_us * 1000) * 1e-3;
  // The frame that waited least is the lowest against the line, not the lowest y: at a rate far
  // from 1 (a fast replay) y itself falls across the second.
  const bool detrended = slope_ != 0.0;
  const double key = count_ > 0 ? y_us - predict_us(t_s) : y_us;
  if (!bucket_open_ || key < bucket_key_) {
    bucket_min_ = {t_s, y_us, detrended};
    bucket_key_ = key;
  }
  bucket_open_ = true;
}

void HostTstModel::close_bucket() {
  ++stats_.buckets;
  const Minimum m = bucket_min_;
  if (count_ > 0 && std::abs(m.y_us - predict_us(m.t_s)) > params_.step_us) {
    ++stats_.outliers;
    pending_[static_cast<std::size_t>(pending_count_++)] = m;
    if (pending_count_ >= params_.steps_to_reset) reset_to_bucket();
    return;
  }
  pending_count_ = 0;
  if (count_ < kWindow) {
    minima_[(head_ + count_++) % kWindow] = m;
  } else {
    minima_[head_] = m;
    head_ = (head_ + 1) % kWindow;
  }
  fit();
}

void HostTstModel::reset_to_bucket() {
  // The outliers in a row agree with each other, not with the line: the host clock stepped.
  ++stats_.resets;
  head_ = 0;
  count_ = 0;
  for (int i = 0; i < pending_count_; ++i) minima_[count_++] = pending_[static_cast<std::size_t>(i)];
  pending_count_ = 0;
  fit();
}

void HostTstModel::fit() {
  const auto at = [&](std::size_t i) -> const Minimum& { return minima_[(head_ + i) % kWindow]; };
  // Once there are enough minima chosen against a rate, the earlier ones (chosen without) go out.
  std::size_t detrended = 0;
  for (std::size_t i = 0; i < count_; ++i) detrended += at(i).detrended ? 1 : 0;
  const bool only_detrended = static_cast<int>(detrended) >= params_.min_buckets_for_drift;
  const auto used = [&](std::size_t i) { return !only_detrended || at(i).detrended; };
  double n = 0, t_mean = 0, y_mean = 0;
  for (std::size_t i = 0; i < count_; ++i) {
    if (!used(i)) continue;
    n += 1;
    t_mean += at(i).t_s;
    y_mean += at(i).y_us;
  }
  t_mean /= n;
  y_mean /= n;
  double stt = 0, sty = 0;
  for (std::size_t i = 0; i < count_; ++i) {
    if (!used(i)) continue;
    const double dt = at(i).t_s - t_mean;
    stt += dt * dt;
    sty += dt * (at(i).y_us - y_mean);
  }
  // Slope in us of y per us of TST (dimensionless: the drift).
  slope_ = n >= params_.min_buckets_for_drift && stt > 0 ? sty / stt * 1e-6 : 0.0;
  anchor_t_s_ = at(count_ - 1).t_s;
  intercept_us_ = y_mean + slope_ * (anchor_t_s_ - t_mean) * 1e6;
  double sum_sq = 0;
  for (std::size_t i = 0; i < count_; ++i) {
    if (!used(i)) continue;
    const double r = at(i).y_us - predict_us(at(i).t_s);
    sum_sq += r * r;
  }
  residual_rms_us_ = std::sqrt(sum_sq / n);
}

TstUs HostTstModel::to_tst(HostNs host_ns) const {
  if (!valid()) return 0;
  // host_rel = tst_rel + intercept + slope * (tst_rel - anchor), all in us from t0.
  const double host_rel_us = static_cast<double>(host_ns - t0_us_ * 1000) * 1e-3;
  const double tst_rel_us = (host_rel_us - intercept_us_ + slope_ * anchor_t_s_ * 1e6) / (1.0 + slope_);
  return t0_us_ + std::llround(tst_rel_us);
}

HostNs HostTstModel::to_host(TstUs tst_us) const {
  if (!valid()) return 0;
  const double y_us = predict_us(static_cast<double>(tst_us - t0_us_) * 1e-6);
  return tst_us * 1000 + std::llround(y_us * 1e3);
}

double HostTstModel::span_s() const {
  if (count_ < 2) return 0;
  return minima_[(head_ + count_ - 1) % kWindow].t_s - minima_[head_].t_s;
}

}  // namespace armap::clock
