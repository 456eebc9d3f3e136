// TST stamps for the MTi-3's samples (rig.md "IMU behaviour").
//
// In SendLatest mode every TS_IMU_PULSE makes the MTi-3 send its latest internal sample. So the
// answer to the pulse at TST p with SampleTimeFine T says exactly two things:
//     sample(T) <= p                         (the sample was taken before the pulse)
//     sample(T + one internal period) > p    (the next one was not yet)
// and nothing more: T counts whole internal samples, so it carries no finer phase. The IMU clock
// is a crystal (~100 ppm off, wandering a few ppm over minutes), so over a window of minutes
// sample(T) is a straight line in T, and the line is pinned only by these inequalities. Between
// two slips (a repeat or a skip, one every period / |drift|: 100 s at 100 ppm) every answer has
// the same phase against its pulse, so the phase is not observable: a slip pins the line to the
// pulse within ~1 us there, and two slips pin its slope.
//
// ImuSampleClock therefore keeps, over the last window_s, every constraint the answers give
// (compressed: between slips only the first and last answer of a run bind), and stamps a sample
// with the centre of the range that the lines meeting all of them allow at its tick count (the
// estimate with the least worst-case error). uncertainty_us() is half that range: a true bound on
// the error as long as the line model holds. It is wide (up to half a period, 5 ms) until the
// answers have seen slips, and a few tens of us once two slips lie in the window (README.md has
// the measured figures).
//
// Causal and pure: a stamp depends on this and earlier messages only; no allocation after the
// constraint store has grown to its bound.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "armap/clock/line_band_bounds.hpp"
#include "armap/types/time.hpp"

namespace armap::clock {

struct ImuSampleClockParams {
  double sample_time_fine_hz = 10000.0;  // SampleTimeFine tick rate (MTi 1-series: 10 kHz)
  double internal_rate_hz = 100.0;       // the IMU's internal sample rate, on its own clock
  // Constraints older than this are dropped. Old ones are loose anyway (max_rate_change below);
  // the window only bounds the work.
  double window_s = 600.0;
  // Prior bound on the IMU clock's rate error against TST: a plain crystal is +-100 ppm; the bound
  // only has to hold, it need not be tight.
  double max_rate_error_ppm = 400.0;
  // Slack on every constraint: the pulse TST is integer us and the sample's true instant is not.
  double slack_us = 1.0;
  // Bound on how fast the rate error itself changes. The line is the tangent of the true clock at
  // the newest answer, so an answer of age a may be off it by 0.5 * this * a^2: its constraint is
  // widened by that. A crystal wandering +-2 ppm over 5 min changes its rate by up to
  // 2 ppm * 2 pi / 300 s = 0.042 ppm/s (sim/sensors' MTi-3 model draws periods of 5-15 min).
  double max_rate_change_ppm_per_s = 0.05;
  // The same for the estimate (the bound above is for uncertainty_us()): the stamp is the centre
  // of the range this smaller allowance leaves, kept inside the bound's range; old slips then
  // still pin the slope when the bound has let them go (measured in README.md).
  double typical_rate_change_ppm_per_s = 0.01;
  // Bound on the stored runs (one per slip in normal operation; hostile input makes one per
  // answer). Older runs go first.
  std::size_t max_runs = 48;
};

struct ImuClockStats {
  std::uint64_t messages = 0;  // every call of stamp()
  std::uint64_t repeats = 0;   // same SampleTimeFine as the previous message
  std::uint64_t skips = 0;     // internal samples jumped over (beyond what the pulse spacing explains)
  std::uint64_t resets = 0;    // tick count inconsistent with the pulse times (IMU restart, wild jump)
  std::uint64_t rejected = 0;  // pulse TST not after the previous one: no stamp
  std::uint64_t refits = 0;    // the window contradicted a straight line; its oldest runs were dropped
  double rate_ppm = 0;         // IMU clock rate error vs TST, positive when the IMU clock runs fast
  // RMS over stamped samples of uncertainty_us() (the half-width of the allowed range).
  double fit_rms_us = 0;
};

class ImuSampleClock {
 public:
  explicit ImuSampleClock(const ImuSampleClockParams& params = {});
  // One MTData2 message answering the pulse at pulse_tst_us. Returns the sample's TST, or nullopt
  // for a repeated sample (same SampleTimeFine as the previous message: SendLatest resends when
  // the IMU clock runs slow; its constraint is still used) or a pulse TST that does not increase.
  // Stamps increase strictly and never pass their pulse.
  std::optional<TstUs> stamp(TstUs pulse_tst_us, std::uint32_t sample_time_fine);
  // Half the range of sample times the constraints allow for the last stamped sample, us.
  double uncertainty_us() const { return uncertainty_us_; }
  const ImuClockStats& stats() const { return stats_; }

 private:
  // Answers between two slips: same offset y = (pulse - origin) - x, x the sample's tick count as
  // nominal us since the origin.
  struct Run {
    double x_first = 0, x_last = 0, y = 0;
  };
  void reset_timeline(TstUs pulse_tst_us, std::uint32_t sample_time_fine);
  void add_answer(double x, double y);
  std::optional<LineBandRange> range_at(double x_now, double curvature_per_us);
  double estimate_offset(double x_now);

  ImuSampleClockParams params_;
  double us_per_tick_;
  double period_us_;  // one internal sample period, nominal IMU us
  double max_slope_;
  double bound_curvature_per_us_, fit_curvature_per_us_;  // 0.5 * rate change, per us of age^2
  ImuClockStats stats_;
  double uncertainty_sum_sq_ = 0;
  std::uint64_t stamped_ = 0;
  double uncertainty_us_ = 0;

  bool have_last_ = false;
  TstUs last_pulse_tst_us_ = 0;
  std::uint32_t last_stf_ = 0;
  std::int64_t ticks_ = 0;  // unwrapped SampleTimeFine since the origin
  TstUs origin_tst_us_ = 0;
  bool have_stamp_ = false;
  TstUs last_stamp_us_ = 0;

  std::vector<Run> runs_;                 // oldest first
  std::vector<BandPoint> upper_, lower_;  // the runs' constraints, reused
};

}  // namespace armap::clock
