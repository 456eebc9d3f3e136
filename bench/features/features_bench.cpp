// FeatureExtractor::extract() on RS-16-sized rotations: 16 rings x 1800 firings (0.2 deg at
// 600 rpm) = 28,800 points per lidar, cast in a 12 m x 8 m room with four pillars and 1 cm range
// noise, emitted block-major like the driver. The odometry budget is 20 ms per dual-lidar scan
// (~57,600 points); features should take a small part of it.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "armap/features/feature_extractor.hpp"

namespace {

using armap::LidarPoint;
using armap::Scan;

double cast_room(double dx, double dy, double dz, double ox, double oy, double oz) {
  double t = 1e9;
  const auto plane = [&](double o, double d, double at) {
    if (std::fabs(d) > 1e-9) {
      const double s = (at - o) / d;
      if (s > 0) t = std::min(t, s);
    }
  };
  plane(ox, dx, 6.0);
  plane(ox, dx, -6.0);
  plane(oy, dy, 4.0);
  plane(oy, dy, -4.0);
  plane(oz, dz, -1.4);
  plane(oz, dz, 1.6);
  const double pillars[4][2] = {{2.5, 1.5}, {-2.5, 1.5}, {2.5, -1.5}, {-2.5, -1.5}};
  for (const auto& c : pillars) {  // vertical cylinders, radius 0.2 m
    const double px = ox - c[0], py = oy - c[1];
    const double a = dx * dx + dy * dy, b = 2 * (px * dx + py * dy), cc = px * px + py * py - 0.04;
    const double disc = b * b - 4 * a * cc;
    if (a > 1e-12 && disc >= 0) {
      const double s = (-b - std::sqrt(disc)) / (2 * a);
      if (s > 0) t = std::min(t, s);
    }
  }
  return t;
}

// One rotation of a lidar at (ox, oy, 0) tilted by tilt_rad about y (the rig's second lidar is
// tilted ~25 deg), points in the lidar frame.
Scan make_rotation(double ox, double oy, double tilt_rad, unsigned seed) {
  Scan s;
  s.complete = true;
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.01);
  const double deg = std::numbers::pi / 180.0;
  for (int firing = 0; firing < 1800; ++firing) {
    const double az = 0.2 * firing * deg;
    for (int laser = 0; laser < 16; ++laser) {
      const double el = (-15.0 + 2.0 * laser) * deg;
      const double lx = std::cos(el) * std::cos(az), ly = std::cos(el) * std::sin(az), lz = std::sin(el);
      // lidar -> world: rotation about y by tilt
      const double wx = std::cos(tilt_rad) * lx + std::sin(tilt_rad) * lz,
                   wz = -std::sin(tilt_rad) * lx + std::cos(tilt_rad) * lz;
      const double r = cast_room(wx, ly, wz, ox, oy, 0.0) + noise(rng);
      LidarPoint p;
      p.x = static_cast<float>(r * lx);
      p.y = static_cast<float>(r * ly);
      p.z = static_cast<float>(r * lz);
      p.ring = static_cast<std::uint16_t>(laser);
      p.dt_ns = firing * 55'500 + laser * 2'800;
      s.points.push_back(p);
    }
  }
  return s;
}

void BM_ExtractOneLidar(benchmark::State& state) {
  const Scan scan = make_rotation(0.7, 0.3, 0.0, 1);
  armap::features::FeatureExtractor fx;
  armap::features::ScanFeatures out;
  for (auto _ : state) {
    fx.extract(scan, out);
    benchmark::DoNotOptimize(out.edges.data());
  }
  state.counters["points"] = static_cast<double>(scan.points.size());
  state.counters["edges"] = out.counts.edges;
  state.counters["planars"] = out.counts.planars;
  state.counters["ns_per_point"] =
      benchmark::Counter(static_cast<double>(scan.points.size()),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ExtractOneLidar)->Unit(benchmark::kMillisecond);

// Both lidars of the rig, one extract() each (features are per lidar, in its own frame).
void BM_ExtractBothLidars(benchmark::State& state) {
  const Scan h = make_rotation(0.7, 0.3, 0.0, 1), t = make_rotation(0.7, 0.3, 25.0 * std::numbers::pi / 180.0, 2);
  armap::features::FeatureExtractor fx;
  armap::features::ScanFeatures out_h, out_t;
  for (auto _ : state) {
    fx.extract(h, out_h);
    fx.extract(t, out_t);
    benchmark::DoNotOptimize(out_h.edges.data());
    benchmark::DoNotOptimize(out_t.edges.data());
  }
  state.counters["points"] = static_cast<double>(h.points.size() + t.points.size());
  state.counters["ns_per_point"] =
      benchmark::Counter(static_cast<double>(h.points.size() + t.points.size()),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ExtractBothLidars)->Unit(benchmark::kMillisecond);

// The same rotation shuffled: the cost of the per-ring time sort when input is not block-major.
void BM_ExtractShuffled(benchmark::State& state) {
  Scan scan = make_rotation(0.7, 0.3, 0.0, 1);
  std::shuffle(scan.points.begin(), scan.points.end(), std::mt19937(5));
  armap::features::FeatureExtractor fx;
  armap::features::ScanFeatures out;
  for (auto _ : state) {
    fx.extract(scan, out);
    benchmark::DoNotOptimize(out.edges.data());
  }
}
BENCHMARK(BM_ExtractShuffled)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
