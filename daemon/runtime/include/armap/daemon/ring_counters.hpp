// What a ring has carried, for the health thread: the producer and the consumer update their own
// counters with relaxed atomics (each counter has one writer, so a load and a store, no locked
// read-modify-write), and any thread reads a snapshot. A hot path never logs; it counts here and a
// slow thread reports (daemon/runtime/README.md).
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>

#include "armap/daemon/spsc_ring.hpp"

namespace armap::daemon {

struct RingCountersSnapshot {
  std::uint64_t pushed = 0;
  std::uint64_t popped = 0;
  std::uint64_t dropped = 0;     // pushes refused because the ring was full
  std::uint64_t high_water = 0;  // the most items the ring held right after a push
};

class RingCounters {
 public:
  // Producer only. size_after: the ring's occupancy right after the push.
  void note_push(std::size_t size_after) noexcept {
    bump(producer_.pushed);
    if (size_after > producer_.high_water.load(std::memory_order_relaxed)) {
      producer_.high_water.store(size_after, std::memory_order_relaxed);
    }
  }
  // Producer only: an item the ring had no room for.
  void note_drop() noexcept { bump(producer_.dropped); }
  // Consumer only.
  void note_pop() noexcept { bump(popped_); }

  // Any thread. Each counter is exact as of some instant; they are not read at one instant.
  RingCountersSnapshot snapshot() const noexcept {
    return {producer_.pushed.load(std::memory_order_relaxed), popped_.load(std::memory_order_relaxed),
            producer_.dropped.load(std::memory_order_relaxed), producer_.high_water.load(std::memory_order_relaxed)};
  }

 private:
  static void bump(std::atomic<std::uint64_t>& counter) noexcept {
    counter.store(counter.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  }

  // The producer's and the consumer's counters on different lines, as the ring's indices are.
  struct alignas(kFalseSharingRange) ProducerCounters {
    std::atomic<std::uint64_t> pushed{0};
    std::atomic<std::uint64_t> dropped{0};
    std::atomic<std::uint64_t> high_water{0};
  } producer_;
  alignas(kFalseSharingRange) std::atomic<std::uint64_t> popped_{0};
};

}  // namespace armap::daemon
