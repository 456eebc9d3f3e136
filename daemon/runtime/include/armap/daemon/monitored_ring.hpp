// An SpscRing that counts what it carries (RingCounters), so a stage's producer cannot forget to
// count a drop: the daemon's rings between threads are these. Same threading rules as SpscRing;
// counters() may be read from any thread.
#pragma once

#include <cstddef>
#include <utility>

#include "armap/daemon/ring_counters.hpp"
#include "armap/daemon/spsc_ring.hpp"

namespace armap::daemon {

template <class T>
class MonitoredRing {
 public:
  explicit MonitoredRing(std::size_t capacity) : ring_(capacity) {}

  // Producer. A full ring counts a drop and returns false; the caller never retries on a hot path.
  bool try_push(const T& value) { return counted(ring_.try_push(value)); }
  bool try_push(T&& value) { return counted(ring_.try_push(std::move(value))); }
  template <class F>
  bool try_emplace_with(F&& fill) {
    return counted(ring_.try_emplace_with(std::forward<F>(fill)));
  }

  // Consumer.
  T* front() noexcept { return ring_.front(); }
  void pop() noexcept {
    ring_.pop();
    counters_.note_pop();
  }

  std::size_t size_approx() const noexcept { return ring_.size_approx(); }
  std::size_t capacity() const noexcept { return ring_.capacity(); }
  const RingCounters& counters() const noexcept { return counters_; }

 private:
  bool counted(bool pushed) noexcept {
    if (pushed) {
      counters_.note_push(ring_.size_approx());
    } else {
      counters_.note_drop();
    }
    return pushed;
  }

  SpscRing<T> ring_;
  RingCounters counters_;
};

}  // namespace armap::daemon
