// The replay's clock: the absolute schedule, the pacer on a virtual clock (a late send never
// delays the records after it), and the lateness histogram's quantiles.
#include "armap/replay/replay_schedule.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "armap/replay/lateness_histogram.hpp"

namespace armap::replay {
namespace {

using std::chrono::microseconds;
using std::chrono::milliseconds;
using std::chrono::nanoseconds;

constexpr HostNs kOrigin = 1'778'578'207'218'420'930;  // a bundle's first host stamp

TEST(ReplaySchedule, TheKthRecordIsDueAtStartPlusItsOffsetOverTheSpeed) {
  const ReplayClock::time_point start{milliseconds(5000)};
  const ReplaySchedule one(start, kOrigin, ReplaySpeed::times(1));
  const ReplaySchedule four(start, kOrigin, ReplaySpeed::times(4));
  const ReplaySchedule half(start, kOrigin, ReplaySpeed::times(0.5));
  for (const HostNs offset : {HostNs{0}, HostNs{1}, HostNs{999'999}, HostNs{1'332'123'457}, HostNs{3'600'000'000'001}}) {
    EXPECT_EQ(one.due(kOrigin + offset), start + nanoseconds(offset)) << offset;
    EXPECT_EQ(four.due(kOrigin + offset), start + nanoseconds((offset + 2) / 4)) << offset;  // rounded to the ns
    EXPECT_EQ(half.due(kOrigin + offset), start + nanoseconds(2 * offset)) << offset;
  }
}

TEST(ReplaySchedule, RecordsBeforeTheOriginAndEveryRecordAtMaxSpeedAreDueAtStart) {
  const ReplayClock::time_point start{milliseconds(7)};
  EXPECT_EQ(ReplaySchedule(start, kOrigin, ReplaySpeed::times(2)).due(kOrigin - 5'000'000), start);
  const ReplaySchedule max(start, kOrigin, ReplaySpeed::as_fast_as_possible());
  EXPECT_EQ(max.due(kOrigin + 9'000'000'000), start);
}

// A virtual clock: waiting moves it to the due time; a "send" can take time.
struct VirtualClock {
  ReplayClock::time_point now{milliseconds(0)};
  int waits = 0;
  Pacer pacer() {
    return Pacer([this] { return now; },
                 [this](ReplayClock::time_point t) {
                   ++waits;
                   now = t;
                   return true;
                 });
  }
};

TEST(Pacer, ALateSendNeverDelaysTheRecordsAfterIt) {
  VirtualClock clock;
  Pacer pacer = clock.pacer();
  const ReplaySchedule schedule(clock.now, kOrigin, ReplaySpeed::times(1));
  // Records every 10 ms; sending record 2 stalls for 35 ms (a full receiver, a preempted thread).
  std::vector<ReplayClock::time_point> sent_at;
  std::vector<nanoseconds> lateness;
  for (int k = 0; k < 8; ++k) {
    const auto late = pacer.await(schedule.due(kOrigin + HostNs{k} * 10'000'000));
    ASSERT_TRUE(late.has_value());
    lateness.push_back(std::chrono::duration_cast<nanoseconds>(*late));
    sent_at.push_back(clock.now);
    if (k == 2) clock.now += milliseconds(35);
  }
  // Records 3, 4 and 5 fell due during the stall and go at once, late; record 6 (due at 60 ms) and
  // every one after it leave exactly on time: the schedule did not move.
  const std::vector<int> expected_at_ms = {0, 10, 20, 55, 55, 55, 60, 70};
  const std::vector<int> expected_late_ms = {0, 0, 0, 25, 15, 5, 0, 0};
  for (std::size_t k = 0; k < sent_at.size(); ++k) {
    EXPECT_EQ(sent_at[k], ReplayClock::time_point{milliseconds(expected_at_ms[k])}) << k;
    EXPECT_EQ(lateness[k], milliseconds(expected_late_ms[k])) << k;
  }
}

TEST(Pacer, AWaitThatReturnsEarlyIsRepeatedAndOneThatGivesUpEndsTheWait) {
  ReplayClock::time_point now{milliseconds(0)};
  int waits = 0;
  // Each wait returns after 1 ms (a camera trigger woke it).
  Pacer pacer([&] { return now; },
              [&](ReplayClock::time_point) {
                ++waits;
                now += milliseconds(1);
                return true;
              });
  const auto late = pacer.await(ReplayClock::time_point{milliseconds(3)});
  ASSERT_TRUE(late.has_value());
  EXPECT_EQ(*late, ReplayClock::duration::zero());
  EXPECT_EQ(waits, 3);

  Pacer giving_up([&] { return now; }, [](ReplayClock::time_point) { return false; });
  EXPECT_FALSE(giving_up.await(now + milliseconds(1)).has_value());
  EXPECT_TRUE(giving_up.await(now).has_value());  // already due: no wait at all
}

TEST(LatenessHistogram, QuantilesAreNearestRankAndNeverUnderstate) {
  LatenessHistogram h;
  EXPECT_EQ(h.quantile(0.5), nanoseconds(0));
  // 98 sends 10.4 µs late, one 3.25 ms late, one 420 ms late.
  for (int i = 0; i < 98; ++i) h.add(nanoseconds(10'400));
  h.add(microseconds(3250));
  h.add(milliseconds(420));
  EXPECT_EQ(h.count(), 100u);
  EXPECT_EQ(h.quantile(0.5), microseconds(11));    // the upper edge of its 1 µs bin
  EXPECT_EQ(h.quantile(0.98), microseconds(11));
  EXPECT_EQ(h.quantile(0.99), microseconds(3260));  // 10 µs bins from 1 ms
  EXPECT_EQ(h.quantile(1.0), milliseconds(420));    // 100 µs bins from 10 ms: edge 420.1 ms, capped at the max
  EXPECT_EQ(h.max(), milliseconds(420));
}

TEST(LatenessHistogram, BeyondASecondTheMaximumIsExactAndEarlyCountsAsOnTime) {
  LatenessHistogram h;
  h.add(nanoseconds(-500));
  h.add(milliseconds(2500));
  EXPECT_EQ(h.quantile(0.5), microseconds(1));  // the on-time sample sits in the first bin
  EXPECT_EQ(h.quantile(1.0), milliseconds(2500));
  EXPECT_EQ(h.max(), milliseconds(2500));
}

}  // namespace
}  // namespace armap::replay
