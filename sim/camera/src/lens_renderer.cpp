#include "armap/sim/camera/lens_renderer.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>

namespace armap::sim {
namespace {

constexpr int kTile = 4;  // 4 x 4 pixels: one 16-ray packet of neighbouring directions
constexpr int kLutSize = 4096;

// Linear light to 8-bit sRGB (IEC 61966-2-1), tabulated on 4096 steps.
const std::array<std::uint8_t, kLutSize + 1>& srgb_table() {
  static const std::array<std::uint8_t, kLutSize + 1> table = [] {
    std::array<std::uint8_t, kLutSize + 1> t{};
    for (int i = 0; i <= kLutSize; ++i) {
      const double c = static_cast<double>(i) / kLutSize;
      const double s = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
      t[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(std::lround(std::clamp(s, 0.0, 1.0) * 255.0));
    }
    return t;
  }();
  return table;
}

void put_rgb(std::uint8_t* px, const Eigen::Vector3f& linear, float exposure) {
  const std::uint8_t* lut = srgb_table().data();
  const float scale = exposure * kLutSize;
  for (int k = 0; k < 3; ++k) {
    const float c = linear[k] * scale + 0.5f;
    px[k] = lut[c <= 0.0f ? 0 : c >= kLutSize ? kLutSize : static_cast<int>(c)];
  }
}

struct TileRays {
  std::array<Eigen::Vector3d, 16> dirs;
  std::array<double, 16> times;
  std::array<RayHit, 16> hits;
  std::array<std::uint8_t, 16> got;
  std::array<std::size_t, 16> pixel;
};

}  // namespace

std::uint16_t range_to_mm(double range_m) {
  if (!(range_m > 0.0)) return 0;
  const double mm = std::round(range_m * 1000.0);
  return mm <= 65535.0 ? static_cast<std::uint16_t>(mm) : std::uint16_t{0};
}

LensImage render_lens(const RayCaster& caster, const LensRays& rays, const SceneShader& shader, const LensShot& shot,
                      const RangeRunner& runner) {
  LensImage img;
  render_lens_into(caster, rays, shader, shot, img, runner);
  return img;
}

void render_lens_into(const RayCaster& caster, const LensRays& rays, const SceneShader& shader, const LensShot& shot,
                      LensImage& img, const RangeRunner& runner) {
  const int w = rays.width(), h = rays.height();
  img.width = w;
  img.height = h;
  img.rgb.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  img.range_mm.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  const Eigen::Matrix3d R = shot.T_world_lens.rotation_matrix();
  const Eigen::Vector3d origin = shot.T_world_lens.translation();
  const double pixel_angle = rays.pixel_angle_rad();
  const auto exposure = static_cast<float>(shot.exposure);
  std::atomic<std::uint64_t> hit_count{0};

  const auto tile_rows = [&](std::size_t begin, std::size_t end) {
    TileRays t;
    t.times.fill(shot.t_s);
    std::uint64_t hits = 0;
    for (std::size_t ty = begin; ty < end; ++ty) {
      const int v0 = static_cast<int>(ty) * kTile;
      for (int u0 = 0; u0 < w; u0 += kTile) {
        std::size_t n = 0;
        for (int v = v0; v < std::min(v0 + kTile, h); ++v) {
          for (int u = u0; u < std::min(u0 + kTile, w); ++u) {
            const std::size_t i = static_cast<std::size_t>(v) * static_cast<std::size_t>(w) + static_cast<std::size_t>(u);
            if (!rays.valid(i)) {  // outside the field of view: black, no depth
              img.rgb[3 * i] = img.rgb[3 * i + 1] = img.rgb[3 * i + 2] = 0;
              img.range_mm[i] = 0;
              continue;
            }
            t.dirs[n] = (R * rays.ray(i).cast<double>()).normalized();
            t.pixel[n++] = i;
          }
        }
        if (n == 0) continue;
        caster.cast_fan(origin, t.dirs.data(), t.times.data(), n, kMaxImageRangeM, t.hits.data(), t.got.data());
        for (std::size_t k = 0; k < n; ++k) {
          std::uint8_t* px = &img.rgb[t.pixel[k] * 3];
          if (t.got[k] == 0) {
            put_rgb(px, shader.sky(t.dirs[k]), exposure);
            img.range_mm[t.pixel[k]] = 0;
            continue;
          }
          ++hits;
          const RayHit& hit = t.hits[k];
          const Eigen::Vector3d point = origin + hit.range_m * t.dirs[k];
          // The pixel's footprint, stretched where the surface is seen at a grazing angle.
          const double grazing = std::max(std::abs(hit.normal.dot(t.dirs[k])), 0.2);
          put_rgb(px, shader.surface(hit, point, hit.range_m * pixel_angle / grazing), exposure);
          img.range_mm[t.pixel[k]] = range_to_mm(hit.range_m);
        }
      }
    }
    hit_count += hits;
  };
  const auto rows = static_cast<std::size_t>((h + kTile - 1) / kTile);
  if (runner) {
    runner(rows, tile_rows);
  } else {
    tile_rows(0, rows);
  }
  img.rays = rays.valid_count();
  img.hits = hit_count.load();
}

}  // namespace armap::sim
