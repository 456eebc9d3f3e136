// One lens image's depth map from a mesh (core/mesh depth_map.hpp), one core: the goal is
// at most 1 s for a full-size (2304 x 3840) map. The mesh is a 20 x 10 x 3 m room tessellated at
// 5 cm (0.46 M triangles, the density of the mapper's Poisson meshes: office 60 s has 1.8 M over a
// larger floor), the lens at its centre looking along a wall. Also the fisheye unprojection alone
// and the ray casting alone, to say where the time goes. Figures: docs/mapping.md "Depth maps".
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "armap/mesh/depth_map.hpp"

namespace {

using armap::mesh::TriangleMesh;
using V = Eigen::Vector3f;

void add_quad_grid(TriangleMesh& m, const V& origin, const V& u, const V& v, int nu, int nv) {
  const auto base = static_cast<std::uint32_t>(m.vertices.size());
  for (int j = 0; j <= nv; ++j) {
    for (int i = 0; i <= nu; ++i) m.vertices.push_back(origin + u * static_cast<float>(i) + v * static_cast<float>(j));
  }
  const auto at = [&](int i, int j) { return base + static_cast<std::uint32_t>(j * (nu + 1) + i); };
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  }
}

const TriangleMesh& room() {
  static const TriangleMesh m = [] {
    TriangleMesh r;
    const float s = 0.05f;
    add_quad_grid(r, V(0, 0, 0), V(s, 0, 0), V(0, s, 0), 400, 200);  // floor
    add_quad_grid(r, V(0, 0, 3), V(s, 0, 0), V(0, s, 0), 400, 200);  // ceiling
    add_quad_grid(r, V(0, 0, 0), V(s, 0, 0), V(0, 0, s), 400, 60);   // walls
    add_quad_grid(r, V(0, 10, 0), V(s, 0, 0), V(0, 0, s), 400, 60);
    add_quad_grid(r, V(0, 0, 0), V(0, s, 0), V(0, 0, s), 200, 60);
    add_quad_grid(r, V(20, 0, 0), V(0, s, 0), V(0, 0, s), 200, 60);
    return r;
  }();
  return m;
}

armap::KannalaBrandt nominal(double scale) {
  return {930.0 * scale, 930.0 * scale, 1152.0 * scale, 1920.0 * scale, 0.02, -0.01, 0.003, -0.0005};
}

armap::Pose3d lens_pose() {
  Eigen::Matrix3d R;  // optical z along map +x, x along -y, y along -z
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return {R, Eigen::Vector3d(6.0, 5.0, 1.8)};
}

void BM_DepthMap(benchmark::State& state) {
  const double scale = static_cast<double>(state.range(0)) / 100.0;
  const armap::mesh::MeshRayCaster caster(room());
  const armap::FisheyeModel lens(nominal(scale));
  const int w = static_cast<int>(std::lround(2304 * scale)), h = static_cast<int>(std::lround(3840 * scale));
  std::size_t with_depth = 0;
  for (auto _ : state) {
    const armap::mesh::DepthImage d = armap::mesh::render_depth(caster, lens, w, h, lens_pose());
    with_depth = 0;
    for (const std::uint16_t v : d.mm) with_depth += v > 0;
    benchmark::DoNotOptimize(d.mm.data());
  }
  state.counters["pixels"] = static_cast<double>(w) * h;
  state.counters["with_depth"] = static_cast<double>(with_depth);
  state.counters["triangles"] = static_cast<double>(room().triangles.size());
}
BENCHMARK(BM_DepthMap)->Arg(100)->Arg(50)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The same with the lens's rays worked out once (armap-map: once per lens, shared by its captures).
void BM_DepthMapFromLensRays(benchmark::State& state) {
  const double scale = static_cast<double>(state.range(0)) / 100.0;
  const armap::mesh::MeshRayCaster caster(room());
  const int w = static_cast<int>(std::lround(2304 * scale)), h = static_cast<int>(std::lround(3840 * scale));
  const armap::mesh::LensRays rays(armap::FisheyeModel(nominal(scale)), w, h);
  for (auto _ : state) {
    const armap::mesh::DepthImage d = armap::mesh::render_depth(caster, rays, lens_pose());
    benchmark::DoNotOptimize(d.mm.data());
  }
  state.counters["pixels"] = static_cast<double>(w) * h;
}
BENCHMARK(BM_DepthMapFromLensRays)->Arg(100)->Arg(50)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_UnprojectFullImage(benchmark::State& state) {
  const armap::FisheyeModel lens(nominal(1.0));
  for (auto _ : state) {
    double sum = 0.0;
    for (int v = 0; v < 3840; ++v) {
      for (int u = 0; u < 2304; ++u) {
        if (const auto r = lens.unproject(Eigen::Vector2d(u, v))) sum += r->z();
      }
    }
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_UnprojectFullImage)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
