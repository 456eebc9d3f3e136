// armap-map's WorkerPool: every index exactly once on every call, thousands of calls in a row (the
// odometry hands it ~5 searches a sweep), the calling thread working too, and the first exception
// rethrown with the pool still usable afterwards.
#include "worker_pool.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace armap::tools {
namespace {

TEST(WorkerPool, EveryIndexOnceOnEveryCall) {
  WorkerPool pool(3);
  for (int call = 0; call < 2000; ++call) {
    const std::size_t n = static_cast<std::size_t>(call % 17);
    std::vector<std::atomic<int>> hits(n);
    pool.run(n, [&](std::size_t k) { ++hits[k]; });
    for (std::size_t k = 0; k < n; ++k) ASSERT_EQ(hits[k].load(), 1) << "call " << call << " index " << k;
  }
}

TEST(WorkerPool, UsesMoreThanOneThread) {
  WorkerPool pool(2);
  std::set<std::thread::id> ids;
  std::mutex m;
  std::atomic<int> waiting{0};
  // Two indices that each wait for the other to start: only two threads finish them.
  pool.run(2, [&](std::size_t) {
    {
      std::lock_guard lock(m);
      ids.insert(std::this_thread::get_id());
    }
    ++waiting;
    while (waiting.load() < 2) std::this_thread::yield();
  });
  EXPECT_EQ(ids.size(), 2u);
}

TEST(WorkerPool, RethrowsAndStaysUsable) {
  WorkerPool pool(2);
  EXPECT_THROW(pool.run(100, [](std::size_t k) {
                 if (k == 37) throw std::runtime_error("piece 37");
               }),
               std::runtime_error);
  std::atomic<int> sum{0};
  pool.run(10, [&](std::size_t k) { sum += static_cast<int>(k); });
  EXPECT_EQ(sum.load(), 45);
}

TEST(WorkerPool, RangeRunnerCoversTheRange) {
  WorkerPool pool(2);
  const RangeRunner run = pool.range_runner();
  std::vector<std::atomic<int>> hits(8);
  run(8, [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k) ++hits[k];
  });
  for (auto& h : hits) EXPECT_EQ(h.load(), 1);
}

}  // namespace
}  // namespace armap::tools
