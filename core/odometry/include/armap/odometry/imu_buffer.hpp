// The recent IMU samples (TST-stamped, base frame) and the rotation they integrate to between two
// instants: what de-skew and the motion prior need from the gyro.
//
// Samples arrive at 100 Hz from the IMU clock (core/clock) in TST order; out-of-order or duplicate
// stamps are refused (counted) rather than sorted, because a stamp that goes back means the clock
// model reset and mixing the two timelines would integrate garbage. The buffer keeps a bounded
// time window (the sweep being processed plus a margin), so memory does not grow with the walk.
#pragma once

#include <cstdint>
#include <deque>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "armap/types/imu_sample.hpp"
#include "armap/types/time.hpp"

namespace armap::odometry {

struct ImuBufferCounters {
  std::uint64_t accepted = 0;
  std::uint64_t out_of_order = 0;  // stamp not after the newest sample
  std::uint64_t non_finite = 0;    // NaN/inf gyro or accel
  std::uint64_t gaps = 0;          // consecutive samples further apart than max_gap_us
};

class ImuBuffer {
 public:
  // max_gap_us: two samples further apart than this are not integrated across (rotation_between()
  // reports no coverage); 100 Hz samples are 10 ms apart, a lost sample or a repeat makes 20 ms.
  explicit ImuBuffer(TstUs keep_us = 2'000'000, TstUs max_gap_us = 35'000);

  bool add(const ImuSample& sample);
  // Drops samples older than `tst_us` - keep_us.
  void prune(TstUs now_tst_us);

  bool empty() const { return samples_.empty(); }
  TstUs newest_tst_us() const { return samples_.empty() ? 0 : samples_.back().tst_us; }
  // True when samples bracket [from, to] with no gap above max_gap_us.
  bool covers(TstUs from_tst_us, TstUs to_tst_us) const;

  // Rotation of base at `to` expressed in base at `from` (R_from_to), integrating the bias-corrected
  // rate, linear in time between samples (trapezoid on each piece). Only meaningful if covers().
  Eigen::Quaterniond rotation_between(TstUs from_tst_us, TstUs to_tst_us, const Eigen::Vector3d& gyro_bias) const;
  // Mean bias-corrected rate over [from, to] (rad/s, base frame): the prior for a missing sweep.
  Eigen::Vector3d mean_rate(TstUs from_tst_us, TstUs to_tst_us, const Eigen::Vector3d& gyro_bias) const;
  // Mean specific force over the newest `span_us` (for gravity alignment at start).
  bool mean_accel(TstUs span_us, Eigen::Vector3d& out) const;

  const ImuBufferCounters& counters() const { return counters_; }
  const std::deque<ImuSample>& samples() const { return samples_; }

 private:
  Eigen::Vector3d rate_at(std::size_t i, TstUs t_us) const;  // linear between sample i and i+1
  std::size_t index_at_or_before(TstUs t_us) const;

  TstUs keep_us_;
  TstUs max_gap_us_;
  std::deque<ImuSample> samples_;
  ImuBufferCounters counters_;
};

}  // namespace armap::odometry
