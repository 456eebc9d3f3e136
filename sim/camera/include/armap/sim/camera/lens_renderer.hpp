// One lens image of the simulated world: for every pixel, its ray (lens_rays.hpp) from the lens's
// projection centre, moved to the world by the lens pose, cast against the scene and the people at
// the shutter instant (RayCaster, 16-ray Embree packets over 4 x 4 pixel tiles), shaded
// (scene_shader.hpp) and exposed. Beside the colour, the true range of every pixel.
#pragma once

#include <cstdint>
#include <vector>

#include "armap/sim/camera/lens_rays.hpp"
#include "armap/sim/camera/scene_shader.hpp"
#include "armap/sim/world/ray_caster.hpp"
#include "armap/types/pose.hpp"
#include "armap/types/range_runner.hpp"

namespace armap::sim {

struct LensImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;        // 8-bit sRGB, rows top to bottom, 3 bytes a pixel
  // RAY RANGE in millimetres: the distance from the projection centre to the hit along the pixel's
  // ray (not z-depth); 0 = outside the field of view, no hit, or beyond 65.535 m.
  std::vector<std::uint16_t> range_mm;
  std::uint64_t rays = 0;  // pixels inside the field of view
  std::uint64_t hits = 0;  // of those, the ones that met a surface or a person
};

struct LensShot {
  Pose3d T_world_lens;    // optical frame (z forward, x right, y down) in the scene's world frame
  double t_s = 0.0;       // the shutter instant, simulation seconds: where the people are
  double exposure = 1.0;  // the capture's light level (1: nominal)
};

// Rays reach this far (the largest scenes are ~110 m across); depth stops at 65.535 m.
inline constexpr double kMaxImageRangeM = 2000.0;

// The depth convention: millimetres rounded to nearest, 0 beyond 65.535 m or for no hit.
std::uint16_t range_to_mm(double range_m);

// Pixels outside the lens's field of view are black. Tile rows go through `runner` (empty: this
// thread); the image is the same either way.
LensImage render_lens(const RayCaster& caster, const LensRays& rays, const SceneShader& shader, const LensShot& shot,
                      const RangeRunner& runner = {});
// The same into `out`, whose buffers are reused (every pixel is written): a caller rendering image
// after image of one size touches no new memory.
void render_lens_into(const RayCaster& caster, const LensRays& rays, const SceneShader& shader, const LensShot& shot,
                      LensImage& out, const RangeRunner& runner = {});

}  // namespace armap::sim
