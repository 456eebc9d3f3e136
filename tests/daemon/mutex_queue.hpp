// The reference queue the SPSC ring is measured and checked against: a std::deque under a
// std::mutex, bounded like the ring and with the ring's interface, so one workload runs through
// either (spsc_ring_stress_test, bench/daemon/spsc_ring_bench). Obviously correct, and slow.
#pragma once

#include <cstddef>
#include <deque>
#include <mutex>
#include <utility>

namespace armap::daemon::test {

template <class T>
class MutexQueue {
 public:
  explicit MutexQueue(std::size_t capacity) : capacity_(capacity) {}

  bool try_push(const T& value) {
    const std::lock_guard lock(mutex_);
    if (items_.size() == capacity_) return false;
    items_.push_back(value);
    return true;
  }

  template <class F>
  bool try_emplace_with(F&& fill) {
    const std::lock_guard lock(mutex_);
    if (items_.size() == capacity_) return false;
    std::forward<F>(fill)(items_.emplace_back());
    return true;
  }

  // A deque's push_back leaves references to the other elements valid, so the consumer may read
  // the front outside the lock while the producer appends.
  T* front() {
    const std::lock_guard lock(mutex_);
    return items_.empty() ? nullptr : &items_.front();
  }

  void pop() {
    const std::lock_guard lock(mutex_);
    items_.pop_front();
  }

  std::size_t capacity() const { return capacity_; }

 private:
  std::mutex mutex_;
  std::deque<T> items_;
  std::size_t capacity_;
};

}  // namespace armap::daemon::test
