// Time per sweep of the whole odometry (features, de-skew, registration, map update) on a
// simulated dual-lidar bundle, one core. The bundle is decoded into memory first, so only the
// odometry is timed; every sweep is timed on its own to give p50/p99 and the split per stage.
//   odometry_bench [--bundle DIR] [--seconds S] [google-benchmark flags]
// Default bundle: ARMAP_BENCH_BUNDLE, else out/office-seed1 (made by scripts/run-default.sh).
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <variant>
#include <vector>

#include <benchmark/benchmark.h>

#include "armap/bundle_input/bundle_sensor_reader.hpp"
#include "armap/odometry/odometry_front_end.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct Recording {
  armap::config::RigConfig rig;
  std::vector<std::variant<armap::Scan, armap::ImuSample>> events;  // in arrival order
  std::size_t points = 0, rotations = 0;
};

std::string g_bundle;
double g_seconds = 30.0;

const Recording& recording() {
  static const Recording rec = [] {
    Recording r;
    armap::bundle_input::BundleSensorReader reader(g_bundle);
    r.rig = reader.rig();
    armap::bundle_input::SensorEvent e;
    armap::TstUs first = 0;
    while (reader.next(e)) {
      using Kind = armap::bundle_input::SensorEvent::Kind;
      if (e.kind == Kind::kScan) {
        if (first == 0) first = e.scan.stamp_tst_us;
        if (armap::tst_to_seconds(e.scan.stamp_tst_us - first) > g_seconds) break;
        r.points += e.scan.points.size();
        ++r.rotations;
        r.events.emplace_back(std::move(e.scan));
      } else if (e.kind == Kind::kImu) {
        r.events.emplace_back(e.imu);
      }
    }
    return r;
  }();
  return rec;
}

class Timer final : public armap::odometry::StageObserver {
 public:
  void start() { last_ = Clock::now(); }
  void stage_done(armap::odometry::Stage stage) override {
    const auto now = Clock::now();
    stage_ms[static_cast<std::size_t>(stage)] += std::chrono::duration<double, std::milli>(now - last_).count();
    last_ = now;
  }
  std::array<double, 4> stage_ms{};

 private:
  Clock::time_point last_;
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p / 100.0 * static_cast<double>(v.size() - 1))];
}

void run_pass(benchmark::State& state, const armap::odometry::OdometryParams& params) {
  const Recording& rec = recording();
  std::vector<double> sweep_ms;
  Timer timer;
  std::size_t sweeps = 0, map_bytes = 0;
  for (auto _ : state) {
    armap::odometry::OdometryFrontEnd front(rec.rig, params);
    front.odometry().set_observer(&timer);
    armap::odometry::OdometryResult result;
    auto drain = [&] {
      for (;;) {
        timer.start();
        const auto t0 = Clock::now();
        if (!front.poll(result)) break;
        sweep_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        ++sweeps;
      }
    };
    for (const auto& ev : rec.events) {
      state.PauseTiming();
      if (const auto* scan = std::get_if<armap::Scan>(&ev)) {
        front.add_scan(*scan);  // the copy is not the odometry's cost
      } else {
        front.add_imu(std::get<armap::ImuSample>(ev));
      }
      state.ResumeTiming();
      drain();
    }
    front.finish();
    drain();
    map_bytes = front.odometry().map().memory_bytes();
    benchmark::DoNotOptimize(result.T_map_base);
  }
  const double n = static_cast<double>(std::max<std::size_t>(sweeps, 1));
  state.counters["sweeps"] = static_cast<double>(sweeps) / static_cast<double>(state.iterations());
  state.counters["points_per_sweep"] =
      static_cast<double>(rec.points) / static_cast<double>(rec.rotations) * (params.lidar_mask == 1u ? 1.0 : 2.0);
  state.counters["p50_ms"] = percentile(sweep_ms, 50);
  state.counters["p99_ms"] = percentile(sweep_ms, 99);
  state.counters["max_ms"] = percentile(sweep_ms, 100);
  state.counters["features_ms"] = timer.stage_ms[0] / n;
  state.counters["deskew_ms"] = timer.stage_ms[1] / n;
  state.counters["registration_ms"] = timer.stage_ms[2] / n;
  state.counters["map_update_ms"] = timer.stage_ms[3] / n;
  state.counters["map_MiB"] = static_cast<double>(map_bytes) / (1024.0 * 1024.0);
}

void BM_OdometryBothLidars(benchmark::State& state) { run_pass(state, {}); }
void BM_OdometryHorizontalLidar(benchmark::State& state) {
  armap::odometry::OdometryParams p;
  p.lidar_mask = 1u;
  run_pass(state, p);
}

BENCHMARK(BM_OdometryBothLidars)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_OdometryHorizontalLidar)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

int main(int argc, char** argv) {
  const char* env = std::getenv("ARMAP_BENCH_BUNDLE");
  g_bundle = env != nullptr ? env : "out/office-seed1";
  std::vector<char*> rest{argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--bundle") == 0 && i + 1 < argc) {
      g_bundle = argv[++i];
    } else if (std::strcmp(argv[i], "--seconds") == 0 && i + 1 < argc) {
      g_seconds = std::atof(argv[++i]);
    } else {
      rest.push_back(argv[i]);
    }
  }
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  std::printf("bundle %s, first %.0f s\n", g_bundle.c_str(), g_seconds);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
