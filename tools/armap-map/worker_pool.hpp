// Threads that stay: fn(k) for every k in [0, n) on the pool's helpers and the calling thread,
// for work handed over thousands of times a run (the odometry's correspondence search: ~5 times
// a sweep, 1-3 ms each), where parallel_for's thread start per call would cost more than it
// shares. One caller at a time; the first exception a k throws is rethrown by run() once every
// thread has stopped working on it.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "armap/types/range_runner.hpp"

namespace armap::tools {

class WorkerPool {
 public:
  explicit WorkerPool(unsigned threads);  // threads - 1 helpers: the caller is the last one
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  void run(std::size_t n, const std::function<void(std::size_t)>& fn);
  // A RangeRunner that gives each index to the next free thread (the pool must outlive it).
  RangeRunner range_runner();

 private:
  void helper();
  void work();

  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(std::size_t)>* job_ = nullptr;
  std::size_t n_ = 0;
  std::atomic<std::size_t> next_{0};
  unsigned working_ = 0;
  std::uint64_t generation_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
  std::vector<std::thread> helpers_;
};

}  // namespace armap::tools
