// RS-16 simulator throughput on the office scene, one core: packets/s and points/s for both
// lidars together, the bare ray-casting rate for the same ray pattern (so the simulator's own
// per-point cost is the difference), and the MSOP encoder alone.
//   build/bench/lidar_sim_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "armap/sim/world/operator_trajectory.hpp"
#include "armap/sim/world/people.hpp"
#include "armap/sim/world/ray_caster.hpp"
#include "armap/sim/sensors/rs16_packet_encoder.hpp"
#include "armap/sim/sensors/rs16_simulator.hpp"
#include "armap/sim/world/scene.hpp"

namespace {

using namespace armap;
using namespace armap::sim;

constexpr TstUs kOrigin = 1'778'578'200'000'000;
constexpr double kRunS = 60.0;

struct World {
  Scene scene;
  std::unique_ptr<PeopleModel> people;
  std::unique_ptr<RayCaster> caster;
  std::unique_ptr<OperatorTrajectory> trajectory;
};

World& office() {
  static World w = [] {
    World x;
    x.scene = load_scene(scene_path("office"));
    x.people = std::make_unique<PeopleModel>(x.scene.people);
    x.caster = std::make_unique<RayCaster>(x.scene, *x.people);
    x.trajectory = std::make_unique<OperatorTrajectory>(x.scene, 1, kRunS + 1.0);
    return x;
  }();
  return w;
}

Rs16SimConfig lidar(int i) {
  const double d = std::numbers::pi / 180.0;
  Rs16SimConfig c;
  c.lidar_index = static_cast<std::uint8_t>(i);
  c.T_base_lidar_true =
      i == 0 ? Pose3d::from_xyz_rpy({0.05, 0, 0.35}, 0, 0, 0) : Pose3d::from_xyz_rpy({0.12, 0, 0.20}, 0, 25 * d, 0);
  c.vertical_angles_deg = rs16_unit_vertical_angles_deg(10 + static_cast<std::uint64_t>(i));
  c.azimuth_phase_deg = 90.0 * i;
  return c;
}

// Both lidars, one simulated second per iteration, walking through the 60 s run.
void BM_TwoLidarsOffice(benchmark::State& state) {
  World& w = office();
  Rs16Simulator a(lidar(0), *w.trajectory, *w.caster, 1), b(lidar(1), *w.trajectory, *w.caster, 2);
  std::int64_t packets = 0;
  double t = 0.0;
  for (auto _ : state) {
    for (Rs16Simulator* s : {&a, &b}) {
      s->run(t, t + 1.0, kOrigin, [&](const LidarDatagram& d) {
        benchmark::DoNotOptimize(d.payload[100]);
        ++packets;
      });
    }
    t = std::fmod(t + 1.0, kRunS);
  }
  const auto points = static_cast<double>(a.rays_cast() + b.rays_cast());
  state.counters["packets/s"] = benchmark::Counter(static_cast<double>(packets), benchmark::Counter::kIsRate);
  state.counters["points/s"] = benchmark::Counter(points, benchmark::Counter::kIsRate);
  state.counters["sim_s/wall_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["returns_%"] = 100.0 * static_cast<double>(a.returns() + b.returns()) / points;
}
BENCHMARK(BM_TwoLidarsOffice)->Unit(benchmark::kMillisecond)->MinTime(5.0);

// The same kind of rays (16 lasers, full turns, from the walking lidar) through RayCaster::cast
// alone: the floor under the simulator's cost.
void BM_RayCastOnly(benchmark::State& state) {
  World& w = office();
  const Rs16SimConfig c = lidar(0);
  const double d2r = std::numbers::pi / 180.0;
  std::int64_t rays = 0;
  double t = 0.0;
  for (auto _ : state) {
    const Pose3d T = w.trajectory->pose(t) * c.T_base_lidar_true;
    for (int f = 0; f < 1800; ++f) {  // one turn, 0.2 deg apart
      const double a = f * 0.2 * d2r;
      for (int l = 0; l < 16; ++l) {
        const double v = c.vertical_angles_deg[static_cast<std::size_t>(l)] * d2r;
        const Eigen::Vector3d dir =
            T.rotation() * Eigen::Vector3d(std::cos(v) * std::cos(a), -std::cos(v) * std::sin(a), std::sin(v));
        RayHit hit;
        benchmark::DoNotOptimize(w.caster->cast(T.translation(), dir, 150.0, t, hit));
        ++rays;
      }
    }
    t = std::fmod(t + 0.1, kRunS);
  }
  state.counters["rays/s"] = benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RayCastOnly)->Unit(benchmark::kMillisecond)->MinTime(3.0);

void BM_EncodeMsop(benchmark::State& state) {
  Rs16MsopContent c;
  c.header_tst_us = kOrigin;
  for (auto& b : c.blocks)
    for (auto& ch : b.channels) ch = {1234, 56};
  for (auto _ : state) {
    ++c.packet_index;
    auto p = encode_msop(c);
    benchmark::DoNotOptimize(p);
  }
  state.counters["packets/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EncodeMsop);

}  // namespace

BENCHMARK_MAIN();
