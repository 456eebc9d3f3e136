// Ray casting throughput on the built-in scenes, single-threaded, with the RS-16 pattern from
// the rig (lidar_h level at 0.35 m above base, lidar_t tilted 25 deg at 0.20 m) at poses of the
// operator's walk. The simulator needs ~34.6 M rays per simulated minute (2 x 288k points/s);
// 60 s of the office in < 15 s on one core leaves room for ~8 M rays/s.
//
//   raycast_bench --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "armap/types/pose.hpp"
#include "armap/sim/world/operator_trajectory.hpp"
#include "armap/sim/world/people.hpp"
#include "armap/sim/world/ray_caster.hpp"
#include "armap/sim/world/scene.hpp"

namespace {

using armap::Pose3d;
using namespace armap::sim;

constexpr double kDegToRad = std::numbers::pi / 180.0;

struct World {
  Scene scene;
  PeopleModel people;
  PeopleModel no_people;
  RayCaster caster;
  RayCaster static_caster;
  OperatorTrajectory trajectory;
  explicit World(const std::string& name)
      : scene(load_scene(scene_path(name))),
        people(scene.people),
        no_people(std::vector<PersonSpec>{}),
        caster(scene, people),
        static_caster(scene, no_people),
        trajectory(scene, 7, 120.0) {}
};

World& world(const std::string& name) {
  static std::vector<std::unique_ptr<World>> worlds;
  for (auto& w : worlds)
    if (w->scene.name == name) return *w;
  worlds.push_back(std::make_unique<World>(name));
  return *worlds.back();
}

std::vector<Eigen::Vector3d> rs16_directions() {
  // One revolution: 1800 azimuths (0.2 deg at 10 Hz) x 16 lasers at -15..15 deg.
  std::vector<Eigen::Vector3d> dirs;
  for (int a = 0; a < 1800; ++a)
    for (int l = 0; l < 16; ++l) {
      const double az = 2.0 * std::numbers::pi * a / 1800.0, el = (-15.0 + 2.0 * l) * kDegToRad;
      dirs.emplace_back(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    }
  return dirs;
}

enum class Mode { single_ray, fan_of_16 };

// Per iteration: one revolution of each lidar at the pose of the walk at t, then walk on.
void cast_revolutions(benchmark::State& state, const std::string& name, bool with_people, Mode mode) {
  World& w = world(name);
  const RayCaster& caster = with_people ? w.caster : w.static_caster;
  const std::vector<Pose3d> mounts = {Pose3d::from_xyz_rpy({0.05, 0.0, 0.35}, 0.0, 0.0, 0.0),
                                      Pose3d::from_xyz_rpy({0.12, 0.0, 0.20}, 0.0, 25.0 * kDegToRad, 0.0)};
  const std::vector<Eigen::Vector3d> local_dirs = rs16_directions();
  std::vector<Eigen::Vector3d> dirs(local_dirs.size());
  std::vector<double> times(local_dirs.size());
  std::vector<RayHit> hits(local_dirs.size());
  std::vector<std::uint8_t> got(local_dirs.size());
  double t_s = 0.0;
  std::int64_t rays = 0, hit_count = 0;
  for (auto _ : state) {
    for (const Pose3d& mount : mounts) {
      const Pose3d T = w.trajectory.pose(t_s) * mount;
      const Eigen::Matrix3d R = T.rotation_matrix();
      for (std::size_t i = 0; i < local_dirs.size(); ++i) {
        dirs[i] = R * local_dirs[i];
        // Each firing (16 lasers) has its own time, 55.5 us apart, as in the simulator.
        times[i] = t_s + 55.5e-6 * static_cast<double>(i / 16);
      }
      if (mode == Mode::single_ray) {
        for (std::size_t i = 0; i < dirs.size(); ++i)
          got[i] = caster.cast(T.translation(), dirs[i], 200.0, times[i], hits[i]) ? 1 : 0;
      } else {
        for (std::size_t i = 0; i < dirs.size(); i += 16)
          caster.cast_fan(T.translation(), &dirs[i], &times[i], 16, 200.0, &hits[i], &got[i]);
      }
      for (const auto g : got) hit_count += g;
      rays += static_cast<std::int64_t>(dirs.size());
    }
    t_s += 0.37;  // different poses, rooms and people positions
    if (t_s > 115.0) t_s = 0.0;
  }
  state.counters["rays_per_s"] = benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kIsRate);
  state.counters["hit_fraction"] = static_cast<double>(hit_count) / static_cast<double>(rays);
}

void trajectory_pose(benchmark::State& state) {
  World& w = world("office");
  double t_s = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(w.trajectory.pose(t_s));
    t_s += 1.0 / 36000.0;
    if (t_s > 119.0) t_s = 0.0;
  }
}

}  // namespace

BENCHMARK_CAPTURE(cast_revolutions, office_people_single, std::string("office"), true, Mode::single_ray)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cast_revolutions, office_people_fan16, std::string("office"), true, Mode::fan_of_16)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cast_revolutions, office_static_single, std::string("office"), false, Mode::single_ray)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cast_revolutions, office_static_fan16, std::string("office"), false, Mode::fan_of_16)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cast_revolutions, campus_people_single, std::string("campus"), true, Mode::single_ray)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cast_revolutions, campus_people_fan16, std::string("campus"), true, Mode::fan_of_16)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cast_revolutions, campus_static_single, std::string("campus"), false, Mode::single_ray)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cast_revolutions, campus_static_fan16, std::string("campus"), false, Mode::fan_of_16)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cast_revolutions, outdoor_people_single, std::string("outdoor"), true, Mode::single_ray)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cast_revolutions, outdoor_people_fan16, std::string("outdoor"), true, Mode::fan_of_16)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cast_revolutions, outdoor_static_single, std::string("outdoor"), false, Mode::single_ray)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cast_revolutions, outdoor_static_fan16, std::string("outdoor"), false, Mode::fan_of_16)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(trajectory_pose);

BENCHMARK_MAIN();
