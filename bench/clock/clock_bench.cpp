// ns per ImuSampleClock::stamp. The answers follow SendLatest on a 120 ppm fast IMU clock (a skip
// every 83 s, so the window holds ~7 runs); the jittered case puts every answer in a run of its
// own, the most work the clock can be given (max_runs runs).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "armap/clock/imu_sample_clock.hpp"

namespace {

struct Answer {
  armap::TstUs pulse_tst_us;
  std::uint32_t sample_time_fine;
};

std::vector<Answer> send_latest_answers(std::size_t n, double drift_ppm, bool jitter) {
  std::vector<Answer> out;
  out.reserve(n);
  const armap::TstUs origin = 1'778'578'200'000'000;
  for (std::size_t i = 0; i < n; ++i) {
    armap::TstUs pulse = origin + static_cast<armap::TstUs>(i) * 10'000;
    // The IMU's clock in 10 ms samples; the latest at or before the pulse.
    const double tau_samples = 0.37 + static_cast<double>(i) * (1.0 + drift_ppm * 1e-6);
    const auto index = static_cast<std::uint64_t>(std::floor(tau_samples));
    if (jitter) pulse += static_cast<armap::TstUs>((i * 7919) % 13);  // pulses dated off the grid
    out.push_back({pulse, static_cast<std::uint32_t>(index * 100u)});
  }
  return out;
}

void run(benchmark::State& state, bool jitter) {
  const auto answers = send_latest_answers(60'000, 120.0, jitter);  // 10 min at 100 Hz
  armap::clock::ImuSampleClock clock;
  std::size_t i = 0;
  // Warm up to steady state (a full window) before timing.
  for (; i < answers.size() / 2; ++i) clock.stamp(answers[i].pulse_tst_us, answers[i].sample_time_fine);
  for (auto _ : state) {
    if (i == answers.size()) {
      state.PauseTiming();
      clock = armap::clock::ImuSampleClock{};
      for (i = 0; i < answers.size() / 2; ++i) clock.stamp(answers[i].pulse_tst_us, answers[i].sample_time_fine);
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(clock.stamp(answers[i].pulse_tst_us, answers[i].sample_time_fine));
    ++i;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

void BM_StampSteadyState(benchmark::State& state) { run(state, false); }
void BM_StampEveryAnswerOwnRun(benchmark::State& state) { run(state, true); }

}  // namespace

BENCHMARK(BM_StampSteadyState);
BENCHMARK(BM_StampEveryAnswerOwnRun);
BENCHMARK_MAIN();
