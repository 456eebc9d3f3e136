// HostTstModel against a host clock made up here: offset, drift, a minimum bus delay, exponential
// jitter, a tail of held-up frames, a second in which every frame waited, and a clock step.
#include "armap/clock/host_tst_model.hpp"

#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

namespace armap::clock {
namespace {

constexpr TstUs kStart = 1'780'000'000'000'000;  // 2026, as the rig's TST

struct HostClock {
  double offset_ns = 3.2e9;  // host - TST at the start
  double drift = 80e-6;      // host gains 80 ppm
  double step_ns = 0;        // added from step_at_us on
  TstUs step_at_us = -1;
  HostNs at(TstUs tst_us) const {
    const double elapsed_ns = static_cast<double>(tst_us - kStart) * 1e3;
    const double step = step_at_us >= 0 && tst_us >= step_at_us ? step_ns : 0;
    return tst_us * 1000 + std::llround(offset_ns + drift * elapsed_ns + step);
  }
};

constexpr double kMinDelayUs = 150;  // what the model cannot see: every TST comes out this much early

// Feeds 100 pulse frames a second for `seconds` from `from_s`, each received after the minimum delay,
// exponential jitter (mean 300 us) and, one frame in 100, 20 ms held up; `stalled_second` (if >= 0)
// has every frame 12 ms late.
void feed(HostTstModel& model, const HostClock& clock, double from_s, double seconds, std::mt19937_64& rng,
          int stalled_second = -1) {
  std::exponential_distribution<double> jitter_us(1.0 / 300.0);
  std::uniform_int_distribution<int> one_in(0, 99);
  for (int k = static_cast<int>(from_s * 100); k < static_cast<int>((from_s + seconds) * 100); ++k) {
    const TstUs tst = kStart + static_cast<TstUs>(k) * 10'000;
    double delay_us = kMinDelayUs + jitter_us(rng);
    if (one_in(rng) == 0) delay_us += 20'000;
    if (k / 100 == stalled_second) delay_us += 12'000;
    model.add(clock.at(tst) + std::llround(delay_us * 1e3), tst);
  }
}

// How far the model's TST of host instants is from the truth (less the unobservable minimum delay).
double worst_error_us(const HostTstModel& model, const HostClock& clock, double from_s, double to_s) {
  double worst = 0;
  for (double s = from_s; s <= to_s; s += 0.37) {
    const TstUs tst = kStart + std::llround(s * 1e6);
    // The minimum delay passes on the host clock: in TST it is that much over the rate.
    const double err = static_cast<double>(model.to_tst(clock.at(tst)) - tst) + kMinDelayUs / (1.0 + clock.drift);
    worst = std::max(worst, std::abs(err));
  }
  return worst;
}

TEST(HostTstModel, FollowsOffsetAndDriftToTensOfMicroseconds) {
  HostTstModel model;
  EXPECT_FALSE(model.valid());
  EXPECT_EQ(model.to_tst(123), 0);
  HostClock clock;
  std::mt19937_64 rng(7);
  feed(model, clock, 0, 90, rng);
  ASSERT_TRUE(model.valid());
  EXPECT_NEAR(model.drift_ppm(), 80.0, 1.0);
  EXPECT_LT(model.residual_rms_us(), 20.0);
  EXPECT_NEAR(model.span_s(), 63.0, 1.0);  // the window: a minute of seconds
  // Within the window, and 2 s past its newest second (what a live caller asks).
  EXPECT_LT(worst_error_us(model, clock, 30, 91), 25.0);
  // Round trip.
  const HostNs h = clock.at(kStart + 80'000'000);
  EXPECT_LE(std::llabs(model.to_host(model.to_tst(h)) - h), 1000);
  EXPECT_EQ(model.stats().resets, 0U);
  std::printf("drift %.3f ppm, residual rms %.1f us, worst TST error %.1f us\n", model.drift_ppm(),
              model.residual_rms_us(), worst_error_us(model, clock, 30, 91));
}

TEST(HostTstModel, ASecondOfHeldUpFramesIsAnOutlierNotAStep) {
  HostTstModel model;
  HostClock clock;
  std::mt19937_64 rng(8);
  feed(model, clock, 0, 60, rng, /*stalled_second=*/40);
  EXPECT_EQ(model.stats().outliers, 1U);
  EXPECT_EQ(model.stats().resets, 0U);
  EXPECT_LT(worst_error_us(model, clock, 20, 60), 25.0);
}

TEST(HostTstModel, AHostClockStepRestartsTheModelFromTheNewClock) {
  HostTstModel model;
  HostClock clock;
  clock.step_ns = 0.5e9;  // NTP sets the host clock half a second forward
  clock.step_at_us = kStart + 60'000'000;
  std::mt19937_64 rng(9);
  feed(model, clock, 0, 90, rng);
  EXPECT_EQ(model.stats().resets, 1U);
  EXPECT_EQ(model.stats().outliers, 3U);  // the seconds in a row that showed the step
  EXPECT_LT(worst_error_us(model, clock, 70, 90), 25.0);
  EXPECT_NEAR(model.drift_ppm(), 80.0, 5.0);  // 27 s of minima after the step
}

TEST(HostTstModel, AReplayFasterThanRealTimeIsALineToo) {
  // armap-replay --speed 5: TST runs five times faster than the host clock.
  HostTstModel model;
  HostClock clock;
  clock.drift = 1.0 / 5.0 - 1.0;
  std::mt19937_64 rng(10);
  feed(model, clock, 0, 60, rng);
  EXPECT_TRUE(model.settled());
  EXPECT_NEAR(model.drift_ppm(), -800000.0, 10.0);
  // Host jitter of microseconds is five times that in TST.
  EXPECT_LT(worst_error_us(model, clock, 20, 60), 5 * 25.0);
  EXPECT_LE(model.stats().resets, 1U);  // the first seconds, before the rate was known
}

TEST(HostTstModel, LateFramesOfAClosedSecondAreRejected) {
  HostTstModel model;
  const HostClock clock;
  model.add(clock.at(kStart + 2'000'000), kStart + 2'000'000);
  model.add(clock.at(kStart + 500'000), kStart + 500'000);
  EXPECT_EQ(model.stats().rejected, 1U);
}

TEST(HostTstModel, InvalidParametersThrow) {
  HostTstModelParams p;
  p.bucket_s = 0;
  EXPECT_THROW(HostTstModel{p}, std::invalid_argument);
  p = {};
  p.steps_to_reset = 9;
  EXPECT_THROW(HostTstModel{p}, std::invalid_argument);
}

}  // namespace
}  // namespace armap::clock
