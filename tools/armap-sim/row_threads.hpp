// The threads armap-sim lends the camera stage: a RangeRunner (core/types/range_runner.hpp) that
// hands [0, n) out in pieces of `piece` to `threads` threads (the calling one included), the next
// free piece to the next free thread. Each piece writes its own rows, so the images are the same
// on one thread or on all. The first exception a piece throws is rethrown once all have stopped.
#pragma once

#include <sched.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "armap/types/range_runner.hpp"

namespace armap::tools {

// The CPUs this process may run on (taskset, cgroups' cpusets), at least 1.
inline unsigned usable_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return 1;
  return static_cast<unsigned>(std::max(1, CPU_COUNT(&set)));
}

inline RangeRunner row_threads(unsigned threads, std::size_t piece = 8) {
  if (threads <= 1) return {};
  return [threads, piece](std::size_t n, const std::function<void(std::size_t, std::size_t)>& f) {
    std::atomic<std::size_t> next{0};
    std::atomic<bool> failed{false};
    std::exception_ptr error;
    std::mutex error_mutex;
    auto work = [&] {
      try {
        for (std::size_t b; !failed.load() && (b = next.fetch_add(piece)) < n;) f(b, std::min(n, b + piece));
      } catch (...) {
        std::lock_guard lock(error_mutex);
        if (!error) error = std::current_exception();
        failed = true;
      }
    };
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
    work();
    for (std::thread& t : pool) t.join();
    if (error) std::rethrow_exception(error);
  };
}

}  // namespace armap::tools
