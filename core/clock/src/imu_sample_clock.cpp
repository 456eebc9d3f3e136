#include "armap/clock/imu_sample_clock.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace armap::clock {
namespace {

// Two answers' tick counts may differ from their pulses' spacing by less than one internal
// period (each sample lies within a period before its pulse) plus the rate error; 1.5 periods
// leaves room for rounding without letting a restart of the IMU (ticks from ~0) pass.
constexpr double kResetPeriods = 1.5;

}  // namespace

ImuSampleClock::ImuSampleClock(const ImuSampleClockParams& params) : params_(params) {
  if (!(params_.sample_time_fine_hz > 0) || !(params_.internal_rate_hz > 0) ||
      !(params_.internal_rate_hz <= params_.sample_time_fine_hz) || !(params_.window_s > 0) ||
      !(params_.max_rate_error_ppm >= 0 && params_.max_rate_error_ppm < 1e5) || !(params_.slack_us >= 0) ||
      !(params_.max_rate_change_ppm_per_s >= 0 && params_.max_rate_change_ppm_per_s < 1e3) ||
      !(params_.typical_rate_change_ppm_per_s >= 0 &&
        params_.typical_rate_change_ppm_per_s <= params_.max_rate_change_ppm_per_s) ||
      params_.max_runs < 2)
    throw std::invalid_argument("ImuSampleClockParams: rates, window and bounds must be positive and finite");
  us_per_tick_ = 1e6 / params_.sample_time_fine_hz;
  period_us_ = 1e6 / params_.internal_rate_hz;
  max_slope_ = params_.max_rate_error_ppm * 1e-6;
  bound_curvature_per_us_ = 0.5 * params_.max_rate_change_ppm_per_s * 1e-6 * 1e-6;
  fit_curvature_per_us_ = 0.5 * params_.typical_rate_change_ppm_per_s * 1e-6 * 1e-6;
  runs_.reserve(params_.max_runs + 1);
  upper_.reserve(2 * (params_.max_runs + 1));
  lower_.reserve(2 * (params_.max_runs + 1));
}

void ImuSampleClock::reset_timeline(TstUs pulse_tst_us, std::uint32_t sample_time_fine) {
  runs_.clear();
  ticks_ = 0;
  origin_tst_us_ = pulse_tst_us;
  last_stf_ = sample_time_fine;
}

void ImuSampleClock::add_answer(double x, double y) {
  // Equal offsets mean the same phase against the pulses (integer us in, so exact); a line that
  // meets a run's first and last answer meets every answer between them.
  if (!runs_.empty() && std::abs(runs_.back().y - y) < 0.5 && x >= runs_.back().x_last) {
    runs_.back().x_last = x;
  } else {
    runs_.push_back({x, x, y});
  }
  const double window_us = params_.window_s * 1e6;
  std::size_t drop = 0;
  while (drop + 1 < runs_.size() && (runs_[drop].x_last < x - window_us || runs_.size() - drop > params_.max_runs))
    ++drop;
  if (drop > 0) runs_.erase(runs_.begin(), runs_.begin() + static_cast<std::ptrdiff_t>(drop));
}

std::optional<LineBandRange> ImuSampleClock::range_at(double x_now, double curvature_per_us) {
  upper_.clear();
  lower_.clear();
  // The tangent at x_now misses an answer of age a by up to curvature * a^2.
  const auto allowance = [&](double dx) { return curvature_per_us * dx * dx; };
  for (const Run& r : runs_) {
    // sample(x) <= pulse: line(x) <= y; the next sample after the pulse: line(x + P) > y - P.
    for (const double x : {r.x_first - x_now, r.x_last - x_now}) {
      upper_.push_back({x, r.y + allowance(x)});
      lower_.push_back({x + period_us_, r.y - period_us_ - allowance(x + period_us_)});
    }
  }
  return line_band_range(upper_, lower_, max_slope_, params_.slack_us);
}

// line(x_now), where sample_tst(x) = origin + x + line(x); sets the uncertainty.
double ImuSampleClock::estimate_offset(double x_now) {
  std::optional<LineBandRange> bound;
  while (!(bound = range_at(x_now, bound_curvature_per_us_))) {
    // A single run always fits; older runs that contradict the newest go (a missed reset).
    ++stats_.refits;
    runs_.erase(runs_.begin());
  }
  uncertainty_us_ = 0.5 * (bound->hi - bound->lo);
  // The bound's centre leans on old answers only as far as the worst wander lets them; the
  // estimate trusts them as far as a typical one does, inside the bound.
  const auto fit = range_at(x_now, fit_curvature_per_us_);
  const LineBandRange& use = fit ? *fit : *bound;
  stats_.rate_ppm = -0.5 * (use.slope_lo + use.slope_hi) * 1e6;
  return std::clamp(0.5 * (use.lo + use.hi), bound->lo, bound->hi);
}

std::optional<TstUs> ImuSampleClock::stamp(TstUs pulse_tst_us, std::uint32_t sample_time_fine) {
  ++stats_.messages;
  if (have_last_ && pulse_tst_us <= last_pulse_tst_us_) {
    ++stats_.rejected;
    return std::nullopt;
  }
  bool repeat = false;
  if (!have_last_) {
    reset_timeline(pulse_tst_us, sample_time_fine);
  } else {
    // Modular difference: a wrap of the u32 counter is an ordinary step forward.
    const std::uint32_t step = sample_time_fine - last_stf_;
    const bool backwards = step >= 0x8000'0000u;
    const double dt_us = static_cast<double>(pulse_tst_us - last_pulse_tst_us_);
    const double dx_us = static_cast<double>(step) * us_per_tick_;
    const double allowed_us = kResetPeriods * period_us_ + max_slope_ * std::max(dt_us, dx_us) + params_.slack_us;
    if (backwards || std::abs(dx_us - dt_us) > allowed_us) {
      ++stats_.resets;
      reset_timeline(pulse_tst_us, sample_time_fine);
    } else {
      repeat = step == 0;
      if (repeat) ++stats_.repeats;
      const auto samples = static_cast<std::int64_t>(std::llround(dx_us / period_us_));
      const auto pulses = std::max<std::int64_t>(1, std::llround(dt_us / period_us_));
      if (samples > pulses) stats_.skips += static_cast<std::uint64_t>(samples - pulses);
      ticks_ += static_cast<std::int64_t>(step);
      last_stf_ = sample_time_fine;
    }
  }
  have_last_ = true;
  last_pulse_tst_us_ = pulse_tst_us;

  const double x = static_cast<double>(ticks_) * us_per_tick_;
  const double y = static_cast<double>(pulse_tst_us - origin_tst_us_) - x;
  add_answer(x, y);
  const double offset = estimate_offset(x);
  if (repeat) return std::nullopt;

  TstUs t = origin_tst_us_ + static_cast<TstUs>(std::llround(x + offset));
  t = std::min(t, pulse_tst_us);
  if (have_stamp_) t = std::max(t, std::min(last_stamp_us_ + 1, pulse_tst_us));
  have_stamp_ = true;
  last_stamp_us_ = t;
  ++stamped_;
  uncertainty_sum_sq_ += uncertainty_us_ * uncertainty_us_;
  stats_.fit_rms_us = std::sqrt(uncertainty_sum_sq_ / static_cast<double>(stamped_));
  return t;
}

}  // namespace armap::clock
