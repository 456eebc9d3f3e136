// A bounded hand-over of sweeps from the odometry thread to the submap thread (mapping_run.cpp):
// the odometry never waits on disk or on the voxel grids unless the other thread is a whole
// queue behind, and memory stays bounded (capacity sweeps of ~1 MB). Mutex and condition
// variables: two threads, ten handovers a second; nothing here is on a real-time path.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <optional>

namespace armap::tools {

template <typename T>
class SweepQueue {
 public:
  explicit SweepQueue(std::size_t capacity) : capacity_(capacity) {}

  // Blocks while full; false when the consumer has stopped (the item is dropped).
  bool push(T item) {
    std::unique_lock lock(mutex_);
    not_full_.wait(lock, [&] { return items_.size() < capacity_ || stopped_; });
    if (stopped_) return false;
    items_.push_back(std::move(item));
    not_empty_.notify_one();
    return true;
  }
  // No more items will come.
  void close() {
    std::lock_guard lock(mutex_);
    closed_ = true;
    not_empty_.notify_all();
  }
  // The consumer gives up (after an error): producers stop blocking.
  void stop() {
    std::lock_guard lock(mutex_);
    stopped_ = true;
    not_full_.notify_all();
    not_empty_.notify_all();
  }
  // Blocks until an item or the end; empty once closed and drained, or stopped.
  std::optional<T> pop() {
    std::unique_lock lock(mutex_);
    not_empty_.wait(lock, [&] { return !items_.empty() || closed_ || stopped_; });
    if (stopped_ || items_.empty()) return std::nullopt;
    T item = std::move(items_.front());
    items_.pop_front();
    not_full_.notify_one();
    return item;
  }

 private:
  std::size_t capacity_;
  std::mutex mutex_;
  std::condition_variable not_full_, not_empty_;
  std::deque<T> items_;
  bool closed_ = false, stopped_ = false;
};

}  // namespace armap::tools
