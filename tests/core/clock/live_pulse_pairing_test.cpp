// LivePulsePairing: the counter rule once anchored, re-pairing by arrival when it breaks.
#include <gtest/gtest.h>

#include "armap/clock/live_pulse_pairing.hpp"

namespace armap::clock {
namespace {

constexpr HostNs kPeriod = 10'000'000;  // 100 Hz
constexpr HostNs kSerial = 6'000'000;   // 70 bytes at 115200 baud

TEST(LivePulsePairing, FirstMessageAnswersTheNewestPulseBeforeIt) {
  LivePulsePairing p;
  p.on_pulse(7, 1 * kPeriod);
  p.on_pulse(8, 2 * kPeriod);
  EXPECT_EQ(p.pair(100, 2 * kPeriod + kSerial), 8U);
}

TEST(LivePulsePairing, CounterRuleCarriesThroughLostPulseFramesAndCounterWrap) {
  LivePulsePairing p;
  std::uint16_t counter = 65530;  // wraps during the run
  for (std::uint64_t seq = 0; seq < 40; ++seq) {
    // Frames 10..12 lost on the bus: the IMU still answered those pulses.
    if (seq < 10 || seq > 12) p.on_pulse(seq, static_cast<HostNs>(seq) * kPeriod);
    const auto got = p.pair(counter++, static_cast<HostNs>(seq) * kPeriod + kSerial);
    ASSERT_TRUE(got.has_value()) << seq;
    EXPECT_EQ(*got, seq) << seq;
  }
  EXPECT_EQ(p.stats().reanchors, 0U);
}

// An IMU that stops answering for longer than max_answer_delay (a brown-out: 5 pulses, 50 ms)
// and resumes with its counter where it stopped is paired again by arrival. A single missed
// answer (10 ms) is within the delay a loaded host's serial read may add, so it is not told apart.
TEST(LivePulsePairing, SilentImuIsPairedAgainByArrival) {
  LivePulsePairing p;
  std::uint16_t counter = 0;
  for (std::uint64_t seq = 0; seq < 20; ++seq) {
    p.on_pulse(seq, static_cast<HostNs>(seq) * kPeriod);
    if (seq >= 5 && seq < 10) continue;  // no answers: its counter stays behind by five
    const auto got = p.pair(counter++, static_cast<HostNs>(seq) * kPeriod + kSerial);
    ASSERT_TRUE(got.has_value()) << seq;
    EXPECT_EQ(*got, seq) << seq;
  }
  EXPECT_EQ(p.stats().reanchors, 1U);
}

TEST(LivePulsePairing, NoRecentPulseIsUnpaired) {
  LivePulsePairing p;
  EXPECT_FALSE(p.pair(1, kPeriod).has_value());
  p.on_pulse(1, kPeriod);
  EXPECT_FALSE(p.pair(2, kPeriod + 100'000'000).has_value());  // pulses stopped 100 ms ago
  EXPECT_EQ(p.stats().unpaired, 2U);
}

}  // namespace
}  // namespace armap::clock
