// One lens image of the office on one core: the rig's lens 0 at its full 2304 x 3840 (and at the
// simulator's other scales), at the walk's first capture stop, people included, through the
// 16-ray packets of RayCaster::cast_fan over 4 x 4 pixel tiles. The lens's ray table (built once
// per lens and reused for every capture) is timed on its own, and so are the JPEG and the
// 16-bit depth PNG the simulator writes for each image (docs/simulator.md "Lens images").
//
//   camera_render_bench --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "armap/config/rig_config.hpp"
#include "armap/config/shipped_files.hpp"
#include "armap/io/jpeg.hpp"
#include "armap/io/png.hpp"
#include "armap/sim/camera/lens_renderer.hpp"
#include "armap/sim/camera/lens_rays.hpp"
#include "armap/sim/camera/scene_shader.hpp"
#include "armap/sim/world/operator_trajectory.hpp"
#include "armap/sim/world/people.hpp"
#include "armap/sim/world/ray_caster.hpp"
#include "armap/sim/world/scene.hpp"

namespace {

using namespace armap;
using namespace armap::sim;

struct Office {
  config::RigConfig rig = config::load_rig_config(config::default_rig_path());
  Scene scene = load_scene(scene_path("office"));
  PeopleModel people{scene.people};
  RayCaster caster{scene, people};
  SceneShader shader{scene, people, 1};
  OperatorTrajectory trajectory{scene, 1, 60.0};
  double t_s = trajectory.stops().front().t_begin_s + 0.8;
  LensShot shot{trajectory.pose(t_s) * rig.camera.lenses[0].T_base_cam, t_s, 1.0};
};

Office& office() {
  static Office o;
  return o;
}

const LensRays& rays_at(double scale) {
  static std::unique_ptr<LensRays> table;
  static double table_scale = -1.0;
  if (table_scale != scale) {
    const config::LensConfig lens = scaled_lens(office().rig.camera.lenses[0], scale);
    table = std::make_unique<LensRays>(lens.intrinsics, lens.width, lens.height);
    table_scale = scale;
  }
  return *table;
}

double scale_of(const benchmark::State& state) { return static_cast<double>(state.range(0)) / 100.0; }

void BM_RenderLens(benchmark::State& state) {
  Office& o = office();
  const LensRays& rays = rays_at(scale_of(state));
  LensImage img;
  for (auto _ : state) {
    render_lens_into(o.caster, rays, o.shader, o.shot, img);  // buffers reused, as armap-sim does
    benchmark::DoNotOptimize(img.rgb.data());
  }
  state.counters["Mpixels"] = static_cast<double>(rays.width()) * rays.height() * 1e-6;
  state.counters["hits"] = static_cast<double>(img.hits);
  state.counters["Mrays/s"] = benchmark::Counter(static_cast<double>(img.rays) * 1e-6, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_RenderLens)->Arg(100)->Arg(50)->Arg(25)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_LensRayTable(benchmark::State& state) {
  const config::LensConfig lens = scaled_lens(office().rig.camera.lenses[0], scale_of(state));
  for (auto _ : state) {
    const LensRays rays(lens.intrinsics, lens.width, lens.height);
    benchmark::DoNotOptimize(rays.valid_count());
  }
}
BENCHMARK(BM_LensRayTable)->Arg(100)->Arg(50)->Unit(benchmark::kMillisecond)->UseRealTime();

// Writing one image's files as the simulator does: JPEG quality 90, depth PNG at zlib level 1.
void BM_WriteLensFiles(benchmark::State& state) {
  Office& o = office();
  const LensRays& rays = rays_at(scale_of(state));
  const LensImage img = render_lens(o.caster, rays, o.shader, o.shot);
  const std::string dir = std::filesystem::temp_directory_path() / "armap_camera_bench";
  std::filesystem::create_directories(dir);
  const bool depth = state.range(1) != 0;
  for (auto _ : state) {
    if (depth) {
      io::write_png_gray16(dir + "/depth.png", img.width, img.height, img.range_mm, 1);
    } else {
      io::write_jpeg(dir + "/lens.jpg", img.width, img.height, img.rgb, 90);
    }
  }
  state.counters["MiB"] = static_cast<double>(std::filesystem::file_size(dir + (depth ? "/depth.png" : "/lens.jpg"))) /
                          (1024.0 * 1024.0);
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_WriteLensFiles)
    ->ArgsProduct({{100, 50}, {0, 1}})
    ->ArgNames({"scale%", "depth"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
