// MonitoredRing's counters: pushes, pops, drops of a full ring and the high-water mark, as the
// health thread reads them.
#include "armap/daemon/monitored_ring.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>

namespace armap::daemon {
namespace {

TEST(MonitoredRing, CountsPushesPopsDropsAndTheHighWaterMark) {
  MonitoredRing<int> ring(4);
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(ring.try_push(i));
  ring.pop();
  ring.pop();
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(ring.try_emplace_with([i](int& slot) { slot = 10 + i; }));
  EXPECT_FALSE(ring.try_push(99));  // full: 4 held
  EXPECT_FALSE(ring.try_push(98));
  const RingCountersSnapshot counts = ring.counters().snapshot();
  EXPECT_EQ(counts.pushed, 6U);
  EXPECT_EQ(counts.popped, 2U);
  EXPECT_EQ(counts.dropped, 2U);
  EXPECT_EQ(counts.high_water, 4U);
  EXPECT_EQ(counts.pushed - counts.popped, ring.size_approx());
}

TEST(MonitoredRing, HighWaterIsTheMaximumNotTheLatest) {
  MonitoredRing<int> ring(8);
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(ring.try_push(i));
  for (int i = 0; i < 5; ++i) ring.pop();
  ASSERT_TRUE(ring.try_push(1));
  EXPECT_EQ(ring.counters().snapshot().high_water, 5U);
}

// Every item is either delivered or counted as dropped, with both sides running; read by a
// third thread meanwhile (the health thread), which TSan checks too.
TEST(MonitoredRing, DeliveredPlusDroppedIsEverythingOffered) {
  constexpr int kOffered = 200'000;
  MonitoredRing<int> ring(16);
  std::atomic<bool> done{false};
  std::thread producer([&] {
    for (int i = 0; i < kOffered; ++i) ring.try_push(i);  // a full ring drops, as a receive thread does
    done.store(true, std::memory_order_release);
  });
  std::thread health([&] {
    while (!done.load(std::memory_order_acquire)) {
      const RingCountersSnapshot s = ring.counters().snapshot();
      ASSERT_LE(s.high_water, 16U);
      std::this_thread::yield();
    }
  });
  std::uint64_t delivered = 0;
  int last = -1;
  bool increasing = true;
  while (!done.load(std::memory_order_acquire) || ring.front() != nullptr) {
    if (const int* v = ring.front()) {
      increasing = increasing && *v > last;
      last = *v;
      ++delivered;
      ring.pop();
    } else {
      std::this_thread::yield();
    }
  }
  producer.join();
  health.join();
  const RingCountersSnapshot s = ring.counters().snapshot();
  EXPECT_TRUE(increasing);  // drops leave gaps, never reorder
  EXPECT_EQ(s.popped, delivered);
  EXPECT_EQ(s.pushed, delivered);
  EXPECT_EQ(s.pushed + s.dropped, static_cast<std::uint64_t>(kOffered));
}

}  // namespace
}  // namespace armap::daemon
