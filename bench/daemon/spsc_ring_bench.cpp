// SpscRing between two threads against the mutex + deque reference queue, with the daemon's two
// slot sizes: 64 bytes (an event, an IMU sample) and 1600 bytes (a lidar datagram written in
// place, as recvmmsg would). Throughput: a producer thread fills slots as fast as the queue takes
// them, this thread pops them (items/s, bytes/s). Latency: a producer paced at one item every
// 20 µs stamps each with steady_clock at push; the consumer, polling, records now - stamp at pop
// (p50, p99, p99.9, max as counters, µs). On a shared VM the tail is the scheduler's, not the
// ring's (research/architecture.md section 2); measure the target with isolated cores. With
// ARMAP_BENCH_RT=1 the latency runs again with both threads at SCHED_FIFO 10, as the daemon's
// receive threads run: two busy threads that starve everything else on a 2-core machine for
// about a second, so only on request.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "armap/daemon/spsc_ring.hpp"
#include "armap/daemon/thread_setup.hpp"
#include "mutex_queue.hpp"

namespace {

using armap::daemon::SpscRing;
using armap::daemon::test::MutexQueue;

template <std::size_t Bytes>
struct Slot {
  std::uint64_t sequence;
  std::array<std::uint8_t, Bytes - sizeof(std::uint64_t)> payload;
};

constexpr std::size_t kCapacity = 1024;

template <class Queue, std::size_t Bytes>
void BM_Throughput(benchmark::State& state) {
  const auto items = static_cast<std::uint64_t>(state.range(0));
  Queue queue(kCapacity);
  std::uint64_t checksum = 0;
  for (auto _ : state) {
    std::thread producer([&] {
      for (std::uint64_t s = 0; s < items; ++s) {
        while (!queue.try_emplace_with([s](Slot<Bytes>& slot) {
          slot.sequence = s;
          std::memset(slot.payload.data(), static_cast<int>(s & 0xFF), slot.payload.size());
        })) {
          std::this_thread::yield();
        }
      }
    });
    for (std::uint64_t received = 0; received < items;) {
      const Slot<Bytes>* slot = queue.front();
      if (slot == nullptr) {
        std::this_thread::yield();
        continue;
      }
      checksum += slot->sequence + slot->payload.back();
      queue.pop();
      ++received;
    }
    producer.join();
  }
  benchmark::DoNotOptimize(checksum);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * items));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * items * Bytes));
}

struct Stamped {
  std::int64_t pushed_ns;
  std::array<std::uint8_t, 56> payload;
};

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// state.range(0): the SCHED_FIFO priority of both threads, 0 for SCHED_OTHER.
template <class Queue>
void BM_PacedLatency(benchmark::State& state) {
  const int priority = static_cast<int>(state.range(0));
  if (priority > 0 && std::getenv("ARMAP_BENCH_RT") == nullptr) {
    state.SkipWithError("SCHED_FIFO run only with ARMAP_BENCH_RT=1");
    return;
  }
  const auto set_up = [&](const char* name) {
    const armap::daemon::ThreadSetupReport report = armap::daemon::apply_thread_settings(name, {priority, {}});
    return report.ok() ? std::string() : report.describe();
  };
  const std::string refused = set_up("bench_consumer");
  if (!refused.empty()) {
    state.SkipWithError(refused.c_str());
    return;
  }
  constexpr std::int64_t kPeriodNs = 20'000;
  constexpr std::size_t kItems = 20'000;  // 0.4 s per iteration
  std::vector<std::int64_t> latencies;
  latencies.reserve(kItems * 4);
  Queue queue(kCapacity);
  for (auto _ : state) {
    std::thread producer([&] {
      set_up("bench_producer");
      std::int64_t next = now_ns();
      for (std::size_t i = 0; i < kItems; ++i) {
        while (now_ns() < next) {
        }
        next += kPeriodNs;
        while (!queue.try_emplace_with([](Stamped& slot) { slot.pushed_ns = now_ns(); })) std::this_thread::yield();
      }
    });
    for (std::size_t received = 0; received < kItems;) {
      const Stamped* item = queue.front();
      if (item == nullptr) continue;  // a polling consumer, as a receive loop between polls
      latencies.push_back(now_ns() - item->pushed_ns);
      queue.pop();
      ++received;
    }
    producer.join();
  }
  armap::daemon::apply_thread_settings("bench_consumer", {});
  std::sort(latencies.begin(), latencies.end());
  const auto percentile_us = [&](double p) {
    const auto index = static_cast<std::size_t>(p * static_cast<double>(latencies.size() - 1));
    return static_cast<double>(latencies[index]) / 1000.0;
  };
  state.counters["p50_us"] = percentile_us(0.50);
  state.counters["p99_us"] = percentile_us(0.99);
  state.counters["p999_us"] = percentile_us(0.999);
  state.counters["max_us"] = static_cast<double>(latencies.back()) / 1000.0;
  state.SetItemsProcessed(static_cast<std::int64_t>(latencies.size()));
}

BENCHMARK_TEMPLATE(BM_Throughput, SpscRing<Slot<64>>, 64)->Name("Throughput/SpscRing/64B")->Arg(1'000'000)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_Throughput, MutexQueue<Slot<64>>, 64)->Name("Throughput/MutexQueue/64B")->Arg(1'000'000)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_Throughput, SpscRing<Slot<1600>>, 1600)->Name("Throughput/SpscRing/1600B")->Arg(200'000)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_Throughput, MutexQueue<Slot<1600>>, 1600)->Name("Throughput/MutexQueue/1600B")->Arg(200'000)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_PacedLatency, SpscRing<Stamped>)->Name("PacedLatency/SpscRing/64B")->ArgName("fifo")->Arg(0)->Iterations(3)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_PacedLatency, MutexQueue<Stamped>)->Name("PacedLatency/MutexQueue/64B")->ArgName("fifo")->Arg(0)->Iterations(3)->UseRealTime()->Unit(benchmark::kMillisecond);
// One iteration (0.4 s): two SCHED_FIFO threads busy for longer than sched_rt_runtime_us (0.95 s
// of each second) are throttled, and the throttling would be what the tail measures.
BENCHMARK_TEMPLATE(BM_PacedLatency, SpscRing<Stamped>)->Name("PacedLatency/SpscRing/64B")->ArgName("fifo")->Arg(10)->Iterations(1)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_PacedLatency, MutexQueue<Stamped>)->Name("PacedLatency/MutexQueue/64B")->ArgName("fifo")->Arg(10)->Iterations(1)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
