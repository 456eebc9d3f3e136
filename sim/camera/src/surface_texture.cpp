#include "armap/sim/camera/surface_texture.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include "armap/sim/common/random.hpp"

namespace armap::sim {
namespace {

struct NamedLook {
  std::string_view key;  // matched as a substring of the material's name, first match wins
  SurfacePattern pattern;
  double cell_m;
  Eigen::Vector3f palette;  // tint before normalising (brightness comes from the reflectivity)
};

// Order matters: "car_paint" before "paint", "ceiling" before "tile".
const std::array<NamedLook, 20> kLooks = {{
    {"ceiling", SurfacePattern::kTiles, 0.6, {0.97f, 0.96f, 0.92f}},
    {"car_paint", SurfacePattern::kPaint, 0.0, {0.0f, 0.0f, 0.0f}},  // a seeded strong colour
    {"paint", SurfacePattern::kPaint, 0.0, {0.95f, 0.94f, 0.9f}},
    {"plaster", SurfacePattern::kPaint, 0.0, {0.96f, 0.93f, 0.88f}},
    {"tile", SurfacePattern::kTiles, 0.3, {0.9f, 0.9f, 0.88f}},
    {"linoleum", SurfacePattern::kTiles, 0.3, {0.75f, 0.8f, 0.7f}},
    {"vinyl", SurfacePattern::kTiles, 0.3, {0.8f, 0.76f, 0.7f}},
    {"terrazzo", SurfacePattern::kTiles, 0.5, {0.85f, 0.82f, 0.78f}},
    {"paving", SurfacePattern::kTiles, 0.4, {0.8f, 0.78f, 0.75f}},
    {"carpet", SurfacePattern::kCarpet, 0.5, {0.0f, 0.0f, 0.0f}},  // a seeded muted colour
    {"wood", SurfacePattern::kWood, 0.12, {0.78f, 0.53f, 0.32f}},
    {"door", SurfacePattern::kWood, 0.12, {0.72f, 0.5f, 0.34f}},
    {"bark", SurfacePattern::kWood, 0.05, {0.48f, 0.37f, 0.29f}},
    {"concrete", SurfacePattern::kConcrete, 1.2, {0.95f, 0.93f, 0.9f}},
    {"stone", SurfacePattern::kConcrete, 0.8, {0.9f, 0.88f, 0.82f}},
    {"asphalt", SurfacePattern::kConcrete, 3.0, {0.9f, 0.9f, 0.92f}},
    {"brick", SurfacePattern::kBrick, 0.225, {0.75f, 0.4f, 0.3f}},
    {"metal", SurfacePattern::kMetal, 0.0, {0.86f, 0.89f, 0.93f}},
    {"leaves", SurfacePattern::kFoliage, 0.0, {0.36f, 0.62f, 0.3f}},
    {"light", SurfacePattern::kPlain, 0.0, {1.0f, 1.0f, 0.95f}},
}};

const std::array<Eigen::Vector3f, 4> kCarpetColours = {{
    {0.55f, 0.6f, 0.78f}, {0.55f, 0.7f, 0.55f}, {0.72f, 0.63f, 0.55f}, {0.75f, 0.5f, 0.45f}}};
const std::array<Eigen::Vector3f, 5> kCarColours = {{
    {0.8f, 0.15f, 0.12f}, {0.15f, 0.25f, 0.7f}, {0.85f, 0.85f, 0.85f}, {0.2f, 0.5f, 0.3f}, {0.8f, 0.7f, 0.2f}}};

// How much of a pixel a line of half-width `half_m` covers when the pixel's centre is `d_m` from
// the line's centre: a box filter of the pixel's footprint over the line.
float line_coverage(double d_m, double half_m, double footprint_m) {
  const double fp = std::max(footprint_m, 1e-5);
  const double lo = std::max(d_m - 0.5 * fp, -half_m), hi = std::min(d_m + 0.5 * fp, half_m);
  return hi > lo ? static_cast<float>((hi - lo) / fp) : 0.0f;
}

// Distance from the point (in cell units) to its cell's border, in metres.
double border_distance(double fu, double fv, double cell_u_m, double cell_v_m) {
  return std::min(std::min(fu, 1.0 - fu) * cell_u_m, std::min(fv, 1.0 - fv) * cell_v_m);
}

// Dark flecks (negative contrast) or light ones on top of a pattern: the small, sharp-edged
// structure corner detectors latch onto, at the scale of a few pixels from a metre or two.
float flecks(const ValueNoise& n, double u, double v, double wavelength_m, float threshold, float contrast, double fp,
             double shift) {
  return 1.0f + contrast * n.speckle(u, v, wavelength_m, threshold, fp, shift);
}

float tiles(const SurfaceStyle& s, const ValueNoise& n, double u, double v, double fp) {
  const double cu = u / s.cell_m, cv = v / s.cell_m;
  const double iu = std::floor(cu), iv = std::floor(cv);
  const float tone = 1.0f + band_weight(s.cell_m, fp) * 0.3f *
                               (cell_random(static_cast<std::int64_t>(iu), static_cast<std::int64_t>(iv), s.salt) - 0.5f);
  const float grout = line_coverage(border_distance(cu - iu, cv - iv, s.cell_m, s.cell_m), 0.003, fp);
  const float cloud = 0.14f * n.fbm(u, v, 0.15, 3, fp);
  return tone * (1.0f + cloud) * flecks(n, u, v, 0.018, 0.35f, -0.3f, fp, 11.0) *
         flecks(n, u, v, 0.05, 0.5f, 0.2f, fp, 47.0) * (1.0f - 0.5f * grout);
}

float carpet(const SurfaceStyle& s, const ValueNoise& n, double u, double v, double fp) {
  const double cu = u / s.cell_m, cv = v / s.cell_m;
  const auto iu = static_cast<std::int64_t>(std::floor(cu)), iv = static_cast<std::int64_t>(std::floor(cv));
  // Carpet tiles laid with alternating pile.
  const float pile = 1.0f + band_weight(s.cell_m, fp) * (((iu + iv) & 1) != 0 ? 0.06f : -0.06f);
  const float blotch = 0.2f * n.fbm(u + 13.1, v - 7.7, 0.3, 3, fp);
  return pile * (1.0f + blotch) * flecks(n, u, v, 0.012, 0.3f, -0.35f, fp, 5.0) *
         flecks(n, u, v, 0.03, 0.45f, 0.3f, fp, 71.0);
}

float wood(const SurfaceStyle& s, const ValueNoise& n, double u, double v, double fp) {
  // Planks along u, cell_m wide; each its own tone and its grain shifted along the plank.
  const double cv = v / s.cell_m;
  const double iv = std::floor(cv);
  const auto plank = static_cast<std::int64_t>(iv);
  const float tone = 1.0f + band_weight(s.cell_m, fp) * 0.3f * (cell_random(plank, 0, s.salt) - 0.5f);
  const double shift = 10.0 * static_cast<double>(cell_random(plank, 1, s.salt));
  const double across = (cv - iv) * s.cell_m;
  const float warp = n.fbm((u + shift) * 0.25, across * 4.0, 0.2, 3, fp * 0.25);
  const float rings = band_weight(0.01, fp) *
                      std::sin(static_cast<float>(2.0 * std::numbers::pi * (across / 0.01 + 3.0 * static_cast<double>(warp))));
  const float figure = 0.15f * n.fbm(u + shift, v, 0.25, 4, fp);
  const float seam = line_coverage(std::min(cv - iv, 1.0 - (cv - iv)) * s.cell_m, 0.0015, fp);
  return tone * (1.0f + 0.15f * rings + figure) * flecks(n, u + shift, v, 0.03, 0.55f, -0.35f, fp, 23.0) *
         (1.0f - 0.45f * seam);
}

float paint(const ValueNoise& n, double u, double v, double fp) {
  // Roller marks and a spattered, grainy finish: dark and light flecks of 1-5 cm.
  const float mottle = 0.12f * n.fbm(u, v, 0.4, 3, fp);
  return (1.0f + mottle) * flecks(n, u, v, 0.016, 0.4f, -0.3f, fp, 3.0) * flecks(n, u, v, 0.045, 0.5f, 0.22f, fp, 61.0);
}

float concrete(const SurfaceStyle& s, const ValueNoise& n, double u, double v, double fp) {
  const float cloud = 0.18f * n.fbm(u, v, 0.8, 4, fp);
  // Formwork panels of cell_m x cell_m / 2 with faint seams.
  const double cu = u / s.cell_m, cv = v / (0.5 * s.cell_m);
  const float seam = line_coverage(border_distance(cu - std::floor(cu), cv - std::floor(cv), s.cell_m, 0.5 * s.cell_m),
                                   0.002, fp);
  return (1.0f + cloud) * flecks(n, u, v, 0.009, 0.4f, -0.4f, fp, 31.0) * flecks(n, u, v, 0.035, 0.5f, -0.25f, fp, 7.0) *
         flecks(n, u, v, 0.02, 0.55f, 0.25f, fp, 83.0) * (1.0f - 0.3f * seam);
}

float metal(const ValueNoise& n, double u, double v, double fp) {
  const float brushed = band_weight(0.003, fp) * n.at(u / 0.4, v / 0.003);
  return (1.0f + 0.07f * brushed + 0.12f * n.fbm(u, v, 0.5, 4, fp)) * flecks(n, u, v, 0.02, 0.45f, 0.35f, fp, 13.0) *
         flecks(n, u, v, 0.035, 0.5f, -0.25f, fp, 53.0);
}

// Foliage, glass and anything else: clouds and flecks.
float plain(const ValueNoise& n, double u, double v, double fp, float cloud_contrast, double cloud_m) {
  return (1.0f + cloud_contrast * n.fbm(u, v, cloud_m, 5, fp)) * flecks(n, u, v, 0.025, 0.4f, -0.3f, fp, 19.0) *
         flecks(n, u, v, 0.06, 0.5f, 0.25f, fp, 41.0);
}

Eigen::Vector3f brick(const SurfaceStyle& s, const ValueNoise& n, double u, double v, double fp) {
  constexpr double kCourse = 0.075, kMortarHalf = 0.005;
  const double cv = v / kCourse, iv = std::floor(cv);
  const auto course = static_cast<std::int64_t>(iv);
  const double cu = (u + ((course & 1) != 0 ? 0.5 * s.cell_m : 0.0)) / s.cell_m, iu = std::floor(cu);
  const float r = cell_random(static_cast<std::int64_t>(iu), course, s.salt);
  const float tone = 1.0f + band_weight(kCourse, fp) * 0.35f * (r - 0.5f);
  const Eigen::Vector3f face =
      s.colour * tone * (1.0f + 0.15f * n.fbm(u, v, 0.05, 3, fp)) * flecks(n, u, v, 0.012, 0.4f, -0.3f, fp, 29.0);
  const Eigen::Vector3f mortar = Eigen::Vector3f::Constant(0.55f * s.colour.mean() / 0.48f);
  const float m = line_coverage(border_distance(cu - iu, cv - iv, s.cell_m, kCourse), kMortarHalf, fp);
  return face + m * (mortar - face);
}

Eigen::Vector3f seeded_tint(Random& rng, const NamedLook* look) {
  if (look != nullptr && look->key == "carpet") return kCarpetColours[rng.below(kCarpetColours.size())];
  if (look != nullptr && look->key == "car_paint") return kCarColours[rng.below(kCarColours.size())];
  if (look != nullptr) return look->palette;
  return Eigen::Vector3f(static_cast<float>(rng.uniform(0.6, 1.0)), static_cast<float>(rng.uniform(0.6, 1.0)),
                         static_cast<float>(rng.uniform(0.6, 1.0)));
}

}  // namespace

const char* to_string(SurfacePattern pattern) {
  switch (pattern) {
    case SurfacePattern::kPaint: return "paint";
    case SurfacePattern::kTiles: return "tiles";
    case SurfacePattern::kCarpet: return "carpet";
    case SurfacePattern::kWood: return "wood";
    case SurfacePattern::kConcrete: return "concrete";
    case SurfacePattern::kBrick: return "brick";
    case SurfacePattern::kMetal: return "metal";
    case SurfacePattern::kFoliage: return "foliage";
    case SurfacePattern::kGlass: return "glass";
    case SurfacePattern::kPlain: return "plain";
  }
  return "plain";
}

SurfaceStyle style_for_material(const Material& material, std::uint64_t seed) {
  const NamedLook* look = nullptr;
  for (const NamedLook& l : kLooks) {
    if (material.name.find(l.key) != std::string::npos) {
      look = &l;
      break;
    }
  }
  Random rng(seed, "camera-material:" + material.name);
  SurfaceStyle s;
  s.pattern = look != nullptr ? look->pattern
              : material.name.find("glass") != std::string::npos ? SurfacePattern::kGlass
                                                                  : SurfacePattern::kPlain;
  s.cell_m = look != nullptr && look->cell_m > 0.0 ? look->cell_m : 0.3;
  s.salt = static_cast<std::uint32_t>(rng.next_u64());
  Eigen::Vector3f tint = seeded_tint(rng, look);
  for (int k = 0; k < 3; ++k) tint[k] *= static_cast<float>(1.0 + 0.06 * (2.0 * rng.uniform() - 1.0));
  tint /= std::max(tint.mean(), 1e-3f);
  // Albedo from the lidar's reflectivity at 905 nm: a rough stand-in for the visible one.
  const auto brightness = static_cast<float>(0.05 + 0.8 * std::clamp(material.reflectivity / 100.0, 0.0, 1.0));
  s.colour = (tint * brightness).cwiseMin(0.95f);
  return s;
}

Eigen::Vector2d face_coordinates(const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  const double ax = std::abs(n.x()), ay = std::abs(n.y()), az = std::abs(n.z());
  if (az >= ax && az >= ay) return {p.x(), p.y()};
  if (ax >= ay) return {p.y(), p.z()};
  return {p.x(), p.z()};
}

SurfaceTextures::SurfaceTextures(const std::vector<Material>& materials, std::uint64_t seed) : noise_(seed) {
  for (const Material& m : materials) styles_.push_back(style_for_material(m, seed));
  if (styles_.empty()) styles_.push_back(style_for_material(Material{}, seed));
}

const SurfaceStyle& SurfaceTextures::style(std::uint16_t material) const {
  return material < styles_.size() ? styles_[material] : styles_.front();
}

Eigen::Vector3f SurfaceTextures::albedo(std::uint16_t material, const Eigen::Vector3d& point,
                                        const Eigen::Vector3d& normal, double fp) const {
  const SurfaceStyle& s = style(material);
  const Eigen::Vector2d uv = face_coordinates(point, normal);
  const double u = uv.x(), v = uv.y();
  float m = 1.0f;
  switch (s.pattern) {
    case SurfacePattern::kTiles: m = tiles(s, noise_, u, v, fp); break;
    case SurfacePattern::kCarpet: m = carpet(s, noise_, u, v, fp); break;
    case SurfacePattern::kWood: m = wood(s, noise_, u, v, fp); break;
    case SurfacePattern::kPaint: m = paint(noise_, u, v, fp); break;
    case SurfacePattern::kConcrete: m = concrete(s, noise_, u, v, fp); break;
    case SurfacePattern::kMetal: m = metal(noise_, u, v, fp); break;
    case SurfacePattern::kBrick: return brick(s, noise_, u, v, fp).cwiseMax(0.0f).cwiseMin(1.0f);
    case SurfacePattern::kFoliage: m = plain(noise_, u, v, fp, 0.4f, 0.2); break;
    case SurfacePattern::kGlass: m = plain(noise_, u, v, fp, 0.3f, 1.5); break;
    case SurfacePattern::kPlain: m = plain(noise_, u, v, fp, 0.25f, 0.3); break;
  }
  return (s.colour * std::max(m, 0.0f)).cwiseMin(1.0f);
}

}  // namespace armap::sim
