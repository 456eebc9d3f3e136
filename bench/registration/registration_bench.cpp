// Scan-to-map registration cost on one core. The map: a row of seven furnished rooms (98 m), features
// stored at the default spacing (~60k points, the size of a 50 m local map indoors). The scan: features
// within 30 m of a pose in the middle, 1 cm noise, sub-sampled to 1,000 / 3,000 / 6,000 features
// (about 7 % edges, as the feature extractor gives on RS-16 rooms).
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "armap/registration/scan_to_map.hpp"
#include "synthetic_scene.hpp"

namespace armap::registration {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Fixture {
  testing::FeatureScene map_scene = testing::make_long_building(98.0, 0.1, 0.0);
  testing::FeatureScene scan_scene = testing::make_long_building(98.0, 0.1, 0.5);
  Pose3d truth = Pose3d::from_xyz_rpy({49.0, 0.3, 1.4}, 0.01, -0.02, 0.4);
  testing::FeatureScene full_scan = testing::observe(scan_scene, truth, 30.0, 0.01, 1, 3);

  FeatureMap make_map(const FeatureMapParams& p = {}) const {
    FeatureMap map(p);
    map.insert(FeatureKind::kEdge, map_scene.edges_map);
    map.insert(FeatureKind::kPlanar, map_scene.planars_map);
    return map;
  }
  // Every k-th feature so that about n remain.
  testing::FeatureScene scan(int n) const {
    const std::size_t total = full_scan.edges_map.size() + full_scan.planars_map.size();
    const std::size_t stride = std::max<std::size_t>(1, total / static_cast<std::size_t>(n));
    testing::FeatureScene s;
    for (std::size_t i = 0; i < full_scan.edges_map.size(); i += stride) s.edges_map.push_back(full_scan.edges_map[i]);
    for (std::size_t i = 0; i < full_scan.planars_map.size(); i += stride) {
      s.planars_map.push_back(full_scan.planars_map[i]);
    }
    return s;
  }
  // The prior of a tracking odometry (IMU rotation + constant velocity): a few cm and a fraction of a degree.
  Pose3d prior(double shift_m, double angle_deg) const {
    return Pose3d(so3_exp(Eigen::Vector3d(0.3, -0.5, 1.0).normalized() * angle_deg * kDeg) * truth.rotation(),
                  truth.translation() + shift_m * Eigen::Vector3d(1.0, 1.0, -0.5).normalized());
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

// Times align() of `scan` against `map` from `prior` and reports the figures every align bench shows.
void time_align(benchmark::State& state, const FeatureMap& map, const testing::FeatureScene& scan, const Pose3d& prior,
                const RegistrationParams& params, const Fixture& f) {
  ScanToMapRegistration reg(params);
  RegistrationResult r;
  for (auto _ : state) {
    r = reg.align(map, scan.edges_map, scan.planars_map, prior);
    benchmark::DoNotOptimize(r);
  }
  state.counters["features"] = static_cast<double>(scan.edges_map.size() + scan.planars_map.size());
  state.counters["map_points"] = static_cast<double>(map.count(FeatureKind::kEdge) + map.count(FeatureKind::kPlanar));
  state.counters["iterations"] = r.iterations;
  state.counters["searches"] = r.correspondence_searches;
  state.counters["matches"] = r.edge_matches + r.planar_matches;
  state.counters["err_mm"] = 1e3 * (r.T_map_base.translation() - f.truth.translation()).norm();
  state.counters["err_deg"] = rotation_angle_between(r.T_map_base.rotation(), f.truth.rotation()) / kDeg;
}

// Args: features, prior offset in cm (rotation: offset / 10 degrees), search displacement in mm.
void BM_Align(benchmark::State& state) {
  const Fixture& f = fixture();
  const FeatureMap map = f.make_map();
  const testing::FeatureScene s = f.scan(static_cast<int>(state.range(0)));
  const double offset_m = 0.01 * static_cast<double>(state.range(1));
  RegistrationParams params;
  params.search_displacement_m = 0.001 * static_cast<double>(state.range(2));
  time_align(state, map, s, f.prior(offset_m, 10.0 * offset_m), params, f);
}
BENCHMARK(BM_Align)
    ->Args({1000, 5, 100})
    ->Args({3000, 5, 100})
    ->Args({6000, 5, 100})
    ->Args({3000, 30, 100})
    ->Args({6000, 30, 100})
    ->Args({3000, 5, 0})
    ->Args({3000, 5, 20})
    ->Args({3000, 5, 50})
    ->Args({3000, 30, 0})
    ->Args({3000, 30, 50})
    ->Unit(benchmark::kMillisecond);

// The same with a map accumulated the way the odometry builds it: surfaces sampled every 5 cm with
// 1 cm noise, thinned by the spacing test (denser, randomly packed cells: ~110k points).
void BM_AlignNoisyMap(benchmark::State& state) {
  const Fixture& f = fixture();
  static const testing::FeatureScene dense =
      testing::observe(testing::make_long_building(98.0, 0.05, 0.0), Pose3d::identity(), 1.0e4, 0.01, 1, 5);
  FeatureMap map;
  map.insert(FeatureKind::kEdge, dense.edges_map);
  map.insert(FeatureKind::kPlanar, dense.planars_map);
  const testing::FeatureScene s = f.scan(static_cast<int>(state.range(0)));
  RegistrationParams params;
  params.search_displacement_m = 0.001 * static_cast<double>(state.range(1));
  time_align(state, map, s, f.prior(0.05, 0.5), params, f);
}
// Args: features, search displacement in mm.
BENCHMARK(BM_AlignNoisyMap)
    ->Args({1000, 100})
    ->Args({3000, 100})
    ->Args({6000, 100})
    ->Args({3000, 0})
    ->Args({3000, 50})
    ->Args({6000, 50})
    ->Unit(benchmark::kMillisecond);

// ns per k = 5 query within 1 m, by hash cell size in cm; one body for both point classes.
enum class QueryClass { kPlanars, kEdges };
void run_nearest(benchmark::State& state, QueryClass which) {
  const Fixture& f = fixture();
  FeatureMapParams p;
  p.cell_size_m = 0.01 * static_cast<double>(state.range(0));
  const FeatureMap map = f.make_map(p);
  const auto& source = which == QueryClass::kPlanars ? f.scan(3000).planars_map : f.full_scan.edges_map;
  std::vector<Eigen::Vector3f> queries;
  for (const auto& q : source) queries.push_back((f.truth * q.cast<double>()).cast<float>());
  Eigen::Vector3f out[5];
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(which == QueryClass::kPlanars ? map.nearest(FeatureKind::kPlanar, queries[i], 5, 1.0f, out)
                                                           : map.nearest(FeatureKind::kEdge, queries[i], 5, 1.0f, out));
    if (++i == queries.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
}
void BM_NearestPlanars(benchmark::State& state) { run_nearest(state, QueryClass::kPlanars); }
void BM_NearestEdges(benchmark::State& state) { run_nearest(state, QueryClass::kEdges); }
BENCHMARK(BM_NearestPlanars)->Arg(50)->Arg(100)->Arg(200);
BENCHMARK(BM_NearestEdges)->Arg(50)->Arg(100)->Arg(200);

// One scan's features (6,000, in the map frame) inserted and the map cropped, the operator walking
// 0.1 m per scan (1 m/s at 10 Hz) through a long building, in steady state.
void BM_InsertAndCropPerScan(benchmark::State& state) {
  static const testing::FeatureScene building = testing::make_long_building(300.0, 0.1, 0.3);
  FeatureMap map;
  double x = 10.0;
  std::vector<Eigen::Vector3f> edges, planars;
  auto scan_at = [&](double pos_x) {
    edges.clear();
    planars.clear();
    const Eigen::Vector3d c(pos_x, 0.0, 1.4);
    // A slice of the building ahead of the operator stands in for one scan's features (~6,000).
    for (std::size_t i = static_cast<std::size_t>(pos_x) % 7; i < building.planars_map.size(); i += 7) {
      if ((building.planars_map[i].cast<double>() - c).norm() < 30.0) planars.push_back(building.planars_map[i]);
      if (planars.size() >= 5600) break;
    }
    for (const auto& p : building.edges_map) {
      if ((p.cast<double>() - c).norm() < 30.0) edges.push_back(p);
      if (edges.size() >= 400) break;
    }
  };
  for (int warm = 0; warm < 300; ++warm) {  // fill the 50 m radius first
    scan_at(x);
    map.insert(FeatureKind::kEdge, edges);
    map.insert(FeatureKind::kPlanar, planars);
    map.crop(Eigen::Vector3d(x, 0, 1.4));
    x += 0.1;
  }
  for (auto _ : state) {
    state.PauseTiming();
    scan_at(x);
    state.ResumeTiming();
    map.insert(FeatureKind::kEdge, edges);
    map.insert(FeatureKind::kPlanar, planars);
    map.crop(Eigen::Vector3d(x, 0, 1.4));
    x += 0.1;
    if (x > 280.0) x = 10.0;
  }
  state.counters["map_points"] = static_cast<double>(map.count(FeatureKind::kEdge) + map.count(FeatureKind::kPlanar));
  state.counters["map_MB"] = static_cast<double>(map.memory_bytes()) / 1.0e6;
}
BENCHMARK(BM_InsertAndCropPerScan)->Unit(benchmark::kMicrosecond)->Iterations(2000);

}  // namespace
}  // namespace armap::registration

BENCHMARK_MAIN();
