// ImuSampleClock against the simulator's MTi-3 (sim/sensors): every stamp is compared with the
// true instant of its sample.
#include "armap/clock/imu_sample_clock.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "armap/sim/common/random.hpp"
#include "mti3_truth.hpp"

namespace armap::clock {
namespace {

using test::kOrigin;
using test::Mti3Run;
using test::simulate_mti3;
using test::TrueAnswer;

// Slack for comparing with the bound: stamps are rounded to whole us and the clock's own slack is 1 us.
constexpr double kRoundingUs = 2.0;

struct ErrorSummary {
  std::uint64_t stamped = 0, outside_bound = 0, not_monotonic = 0, after_pulse = 0;
  double max_abs_us = 0;                  // whole run
  double max_abs_after_two_slips_us = 0;  // once two slips have been answered
  double rms_after_two_slips_us = 0;
  std::uint64_t after_two_slips = 0;
};

ErrorSummary replay(ImuSampleClock& clock, const std::vector<TrueAnswer>& answers) {
  ErrorSummary s;
  double sum_sq = 0;
  TstUs last_stamp = std::numeric_limits<TstUs>::min();
  for (const TrueAnswer& a : answers) {
    const auto stamp = clock.stamp(a.pulse_tst_us, a.sample_time_fine);
    if (!stamp) continue;
    ++s.stamped;
    const double err = static_cast<double>(*stamp) - a.sample_tst_us;
    if (std::abs(err) > clock.uncertainty_us() + kRoundingUs) ++s.outside_bound;
    if (*stamp <= last_stamp) ++s.not_monotonic;
    if (*stamp > a.pulse_tst_us) ++s.after_pulse;
    last_stamp = *stamp;
    s.max_abs_us = std::max(s.max_abs_us, std::abs(err));
    if (a.slips_before >= 2) {
      ++s.after_two_slips;
      sum_sq += err * err;
      s.max_abs_after_two_slips_us = std::max(s.max_abs_after_two_slips_us, std::abs(err));
    }
  }
  if (s.after_two_slips) s.rms_after_two_slips_us = std::sqrt(sum_sq / static_cast<double>(s.after_two_slips));
  return s;
}

sim::Mti3SimConfig imu_config(double drift_ppm) {
  sim::Mti3SimConfig c;
  c.clock_drift_ppm = drift_ppm;
  c.sample_time_fine_at_start = 0xFFFF'FFFFu - 50'000u;  // wraps 5 s into the run
  return c;
}

// A plain crystal (|drift| 100-150 ppm: the rig's MTi-3 class and the simulator's range) slips
// every 67-100 s. Once two slips are in, the line is pinned at both; 10 min runs hold 6-9 slips.
// Measured (README.md): max 85-235 us, RMS 31-83 us after the second slip; the bound of 500 us
// is the 1 ms requirement with room for a less kind wander draw.
TEST(ImuSampleClock, StampsMatchTheSimulatedSampleTimesOnceTwoSlipsAreIn) {
  for (const double drift_ppm : {-150.0, -100.0, 100.0, 150.0}) {
    for (const std::uint64_t seed : {1u, 2u}) {
      SCOPED_TRACE(testing::Message() << "drift " << drift_ppm << " ppm, seed " << seed);
      const Mti3Run run = simulate_mti3(imu_config(drift_ppm), 600.0, seed);
      ImuSampleClock clock;
      const ErrorSummary s = replay(clock, run.answers);
      EXPECT_EQ(s.outside_bound, 0u);
      EXPECT_EQ(s.not_monotonic, 0u);
      EXPECT_EQ(s.after_pulse, 0u);
      EXPECT_GT(s.after_two_slips, s.stamped / 2);
      EXPECT_LT(s.max_abs_after_two_slips_us, 500.0);
      EXPECT_LT(s.rms_after_two_slips_us, 150.0);
      // A stamp can never be off by more than half an internal period (the centre of (p - P, p]).
      EXPECT_LE(s.max_abs_us, 5000.0 + kRoundingUs + 1e3 * std::abs(drift_ppm) * 1e-6 * 10.0);
      EXPECT_EQ(clock.stats().resets, 0u);  // the wrap of SampleTimeFine is no reset
      EXPECT_EQ(clock.stats().repeats, run.repeats);
      EXPECT_EQ(clock.stats().skips, run.skips);
      EXPECT_NEAR(clock.stats().rate_ppm, drift_ppm, 5.0);  // drift +- the simulator's 2 ppm wander
    }
  }
}

// A good crystal slips so rarely that the phase stays unobservable for minutes: the stamps are
// then only as good as the bound, which must still hold.
TEST(ImuSampleClock, BoundHoldsWhenSlipsAreRare) {
  for (const double drift_ppm : {-40.0, -10.0, 10.0, 40.0}) {
    SCOPED_TRACE(testing::Message() << "drift " << drift_ppm << " ppm");
    const Mti3Run run = simulate_mti3(imu_config(drift_ppm), 600.0, 3);
    ImuSampleClock clock;
    const ErrorSummary s = replay(clock, run.answers);
    EXPECT_EQ(s.outside_bound, 0u);
    EXPECT_EQ(s.not_monotonic, 0u);
    EXPECT_EQ(s.after_pulse, 0u);
  }
}

// Lost pulses (lost CAN frames the reader could not date, corrupt messages): every 7th answer
// and a 3 s stretch are missing. Neither is a skip or a reset, and the stamps stay as good.
TEST(ImuSampleClock, LostAnswersAreNeitherSkipsNorResets) {
  const Mti3Run run = simulate_mti3(imu_config(120.0), 400.0, 4);
  std::vector<TrueAnswer> kept;
  for (std::size_t i = 0; i < run.answers.size(); ++i) {
    const bool in_gap = i >= 20'000 && i < 20'300;
    if (i % 7 != 3 && !in_gap) kept.push_back(run.answers[i]);
  }
  ImuSampleClock clock;
  const ErrorSummary s = replay(clock, kept);
  EXPECT_EQ(s.outside_bound, 0u);
  EXPECT_EQ(s.not_monotonic, 0u);
  EXPECT_LT(s.max_abs_after_two_slips_us, 500.0);
  EXPECT_EQ(clock.stats().resets, 0u);
  EXPECT_LE(clock.stats().skips, run.skips);
}

// The IMU restarts: its ticks start again from a new value. The clock starts a new timeline
// (one reset), keeps its stamps increasing, and is pinned again after two more slips.
TEST(ImuSampleClock, ImuResetStartsANewTimeline) {
  const Mti3Run run = simulate_mti3(imu_config(-130.0), 600.0, 5);
  std::vector<TrueAnswer> answers = run.answers;
  const std::size_t restart = answers.size() / 3;
  const int slips_at_restart = answers[restart].slips_before;
  for (std::size_t i = restart; i < answers.size(); ++i) {
    answers[i].sample_time_fine -= 123'456'789u;
    answers[i].slips_before -= slips_at_restart;
  }
  ImuSampleClock clock;
  const ErrorSummary s = replay(clock, answers);
  EXPECT_EQ(clock.stats().resets, 1u);
  EXPECT_EQ(s.outside_bound, 0u);
  EXPECT_EQ(s.not_monotonic, 0u);
  EXPECT_EQ(s.after_pulse, 0u);
  // The slips after the restart pin it again: the last minute is as good as before.
  ImuSampleClock fresh;
  const std::vector<TrueAnswer> tail(answers.begin() + static_cast<std::ptrdiff_t>(restart), answers.end());
  const ErrorSummary t = replay(fresh, tail);
  EXPECT_LT(t.max_abs_after_two_slips_us, 500.0);
}

TEST(ImuSampleClock, RepeatedSampleReturnsNothing) {
  ImuSampleClock clock;
  EXPECT_TRUE(clock.stamp(kOrigin, 1000));
  EXPECT_TRUE(clock.stamp(kOrigin + 10'000, 1100));
  EXPECT_FALSE(clock.stamp(kOrigin + 20'000, 1100));
  EXPECT_EQ(clock.stats().repeats, 1u);
  // The answer after a repeat (slow IMU): the sample lies in (pulse - P, pulse], which the repeat
  // narrows to within a us of the pulse before it... here after a 10 ms step: pinned at the pulse.
  const auto s = clock.stamp(kOrigin + 30'000, 1200);
  ASSERT_TRUE(s);
  EXPECT_LE(*s, kOrigin + 30'000);
  EXPECT_EQ(clock.stats().messages, 4u);
}

TEST(ImuSampleClock, NonIncreasingPulseIsRejected) {
  ImuSampleClock clock;
  ASSERT_TRUE(clock.stamp(kOrigin, 500));
  EXPECT_FALSE(clock.stamp(kOrigin, 600));
  EXPECT_FALSE(clock.stamp(kOrigin - 10'000, 600));
  EXPECT_EQ(clock.stats().rejected, 2u);
  EXPECT_TRUE(clock.stamp(kOrigin + 10'000, 600));
}

TEST(ImuSampleClock, HostileInputNeverBreaksTheInvariants) {
  sim::Random rng(99, "clock-hostile");
  ImuSampleClock clock;
  TstUs pulse = 0;
  TstUs last_stamp = std::numeric_limits<TstUs>::min();
  for (int i = 0; i < 20'000; ++i) {
    // Mostly plausible steps, with wild jumps of pulse time and arbitrary tick values.
    const auto kind = rng.below(10);
    pulse += kind == 0 ? static_cast<TstUs>(rng.below(1ull << 40)) : static_cast<TstUs>(1 + rng.below(30'000));
    if (kind == 1) pulse -= static_cast<TstUs>(rng.below(50'000));
    const auto stf = static_cast<std::uint32_t>(kind < 3 ? rng.next_u64() : static_cast<std::uint64_t>(i) * 100u);
    const auto s = clock.stamp(pulse, stf);
    ASSERT_TRUE(std::isfinite(clock.uncertainty_us()));
    ASSERT_TRUE(std::isfinite(clock.stats().rate_ppm));
    if (!s) continue;
    ASSERT_GT(*s, last_stamp);
    ASSERT_LE(*s, pulse);
    last_stamp = *s;
  }
  EXPECT_EQ(clock.stats().messages, 20'000u);
  EXPECT_GT(clock.stats().resets, 0u);
  EXPECT_GT(clock.stats().rejected, 0u);
}

TEST(ImuSampleClock, BadParametersThrow) {
  ImuSampleClockParams p;
  p.internal_rate_hz = 0;
  EXPECT_THROW(ImuSampleClock{p}, std::invalid_argument);
  p = {};
  p.window_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ImuSampleClock{p}, std::invalid_argument);
  p = {};
  p.typical_rate_change_ppm_per_s = 2 * p.max_rate_change_ppm_per_s;
  EXPECT_THROW(ImuSampleClock{p}, std::invalid_argument);
}

}  // namespace
}  // namespace armap::clock
