// Events/s of BundleSensorReader over a whole bundle: pcap + candump + Xbus reading, RS-16
// decoding and scan assembly, the time-server codec, MTData2 parsing and the IMU clock.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "armap/bundle_input/bundle_sensor_reader.hpp"

namespace {

std::string bench_bundle() {
  const char* env = std::getenv("ARMAP_BENCH_BUNDLE");
  return env ? env : ARMAP_DEFAULT_BENCH_BUNDLE;
}

void BM_ReadWholeBundle(benchmark::State& state) {
  const std::string dir = bench_bundle();
  if (!std::filesystem::exists(dir + "/manifest.json")) {
    state.SkipWithError(("no bundle at " + dir + " (set ARMAP_BENCH_BUNDLE)").c_str());
    return;
  }
  std::uint64_t events = 0, scans = 0, imu = 0, points = 0;
  for (auto _ : state) {
    armap::bundle_input::BundleSensorReader reader(dir);
    armap::bundle_input::SensorEvent e;
    while (reader.next(e)) {
      ++events;
      if (e.kind == armap::bundle_input::SensorEvent::Kind::kScan) {
        ++scans;
        points += e.scan.points.size();
      } else if (e.kind == armap::bundle_input::SensorEvent::Kind::kImu) {
        ++imu;
      }
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(events));
  state.counters["scans/s"] = benchmark::Counter(static_cast<double>(scans), benchmark::Counter::kIsRate);
  state.counters["imu/s"] = benchmark::Counter(static_cast<double>(imu), benchmark::Counter::kIsRate);
  state.counters["points/s"] = benchmark::Counter(static_cast<double>(points), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(BM_ReadWholeBundle)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_MAIN();
