// Value noise: seeded random values on a unit lattice, blended smoothly between lattice points, and
// its sum over octaves. The building block of every procedural texture (surface_texture.hpp). The
// per-pixel functions are in this header so the compiler may inline them where the textures call
// them (a full-size lens image calls them ~50 million times).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace armap::sim {

// How much of a pattern of this wavelength a pixel of this footprint can show without aliasing:
// 1 from 4 footprints up, 0 at 2 footprints and below (a box filter's cut-off, linearly blended).
inline float band_weight(double wavelength_m, double footprint_m) {
  if (!(footprint_m > 0.0)) return 1.0f;
  return static_cast<float>(std::clamp(0.5 * wavelength_m / footprint_m - 1.0, 0.0, 1.0));
}

// A uniform value in [0, 1) for the lattice cell (i, j) and a salt: per-tile tones and the like.
float cell_random(std::int64_t i, std::int64_t j, std::uint32_t salt);

class ValueNoise {
 public:
  explicit ValueNoise(std::uint64_t seed);

  // Smooth noise in [-1, 1] with lattice spacing 1 (repeats every 256 units).
  float at(double x, double y) const;
  // Octaves from `wavelength_m` down, each half the wavelength and amplitude of the last, each
  // rotated and shifted so their lattices do not line up; octaves finer than the footprint
  // allows (band_weight) fade out, lowering the contrast but never the mean. Normalised to about
  // [-1, 1] by every octave's amplitude.
  float fbm(double x, double y, double wavelength_m, int octaves, double footprint_m) const;
  // Sharp-edged flecks where the noise of this wavelength (shifted by `shift` lattice units, turned
  // 0.5 rad off the face's axes) exceeds `threshold` (-1..1; 0.4 covers ~16 % of the surface):
  // 0 outside, from 0.55 at the edge (one footprint wide) up to 1 where the noise peaks 0.35 above
  // the threshold, so each fleck has a core of its own; where a pixel is too coarse for them
  // (band_weight), their mean.
  float speckle(double x, double y, double wavelength_m, float threshold, double footprint_m, double shift) const;
  // The mean of speckle() over the surface for `threshold` (measured on the table).
  float speckle_mean(float threshold) const;
  // The share of the surface where the noise exceeds `threshold` (measured on the table).
  float coverage_above(float threshold) const;

  static constexpr int kMaxOctaves = 8;

 private:
  static constexpr int kSize = 256;           // lattice table side (64 K floats: fits the L2 cache)
  static constexpr int kCoverageSteps = 200;  // coverage_above tabulated every 0.01
  std::vector<float> table_;
  std::vector<float> coverage_, speckle_mean_;  // by threshold, every 0.01
};

namespace value_noise_detail {

// Per octave: a rotation (cos, sin) and a shift, fixed, so no two octaves share lattice lines.
struct OctaveFrame {
  double c, s, dx, dy;
};

inline constexpr std::array<OctaveFrame, ValueNoise::kMaxOctaves> kOctaves = {{
    {1.0, 0.0, 0.0, 0.0},
    {0.8253356, 0.5646425, 37.13, -19.71},
    {0.3623577, 0.9320391, -11.47, 53.29},
    {-0.2272021, 0.9738476, 71.03, 5.83},
    {-0.7373937, 0.6754632, -43.61, -88.17},
    {-0.9899925, 0.1411200, 17.77, 29.41},
    {-0.8967584, -0.4425204, -61.09, 13.37},
    {-0.4161468, -0.9092974, 5.51, -71.93},
}};

// Sum of the amplitudes 1, 1/2, 1/4, ... of n octaves.
inline constexpr std::array<float, ValueNoise::kMaxOctaves + 1> kOctaveNorm = {
    0.0f, 1.0f, 1.5f, 1.75f, 1.875f, 1.9375f, 1.96875f, 1.984375f, 1.9921875f};

inline float smooth(float t) { return t * t * (3.0f - 2.0f * t); }

// floor() without the libm call (the build targets baseline x86-64, which has no roundsd);
// texture coordinates stay far inside the int64 range.
inline std::int64_t floor_to_int(double x) {
  const auto i = static_cast<std::int64_t>(x);
  return x < static_cast<double>(i) ? i - 1 : i;
}

}  // namespace value_noise_detail

inline float ValueNoise::at(double x, double y) const {
  using namespace value_noise_detail;
  const std::int64_t fx = floor_to_int(x), fy = floor_to_int(y);
  const float tx = smooth(static_cast<float>(x - static_cast<double>(fx)));
  const float ty = smooth(static_cast<float>(y - static_cast<double>(fy)));
  const auto ix = static_cast<std::size_t>(fx & (kSize - 1));
  const auto iy = static_cast<std::size_t>(fy & (kSize - 1));
  const std::size_t ix1 = (ix + 1) & (kSize - 1), iy1 = (iy + 1) & (kSize - 1);
  const float* row0 = &table_[iy * kSize];
  const float* row1 = &table_[iy1 * kSize];
  const float a = row0[ix] + tx * (row0[ix1] - row0[ix]);
  const float b = row1[ix] + tx * (row1[ix1] - row1[ix]);
  return a + ty * (b - a);
}

inline float ValueNoise::fbm(double x, double y, double wavelength_m, int octaves, double footprint_m) const {
  using namespace value_noise_detail;
  octaves = std::clamp(octaves, 0, kMaxOctaves);
  // Octaves whose wavelength is under two footprints are filtered out entirely: find how many
  // survive first, so the loop below has no exit test.
  double wavelength = wavelength_m;
  int live = 0;
  for (; live < octaves && wavelength > 2.0 * footprint_m; ++live) wavelength *= 0.5;
  const double half_per_footprint = footprint_m > 0.0 ? 0.5 / footprint_m : 1e30;
  float sum = 0.0f, amplitude = 1.0f;
  double inv = 1.0 / wavelength_m;
  wavelength = wavelength_m;
  for (int k = 0; k < live; ++k, wavelength *= 0.5, inv *= 2.0, amplitude *= 0.5f) {
    const auto w = static_cast<float>(std::min(wavelength * half_per_footprint - 1.0, 1.0));  // band_weight, > 0 here
    const OctaveFrame& f = kOctaves[static_cast<std::size_t>(k)];
    sum += w * amplitude * at((f.c * x - f.s * y) * inv + f.dx, (f.s * x + f.c * y) * inv + f.dy);
  }
  return octaves > 0 ? sum / kOctaveNorm[static_cast<std::size_t>(octaves)] : 0.0f;
}

inline float ValueNoise::speckle(double x, double y, double wavelength_m, float threshold, double footprint_m,
                                 double shift) const {
  const float w = band_weight(wavelength_m, footprint_m);
  if (w <= 0.0f) return speckle_mean(threshold);
  constexpr double kCos = 0.8775825618903728, kSin = 0.479425538604203;  // 0.5 rad
  const double inv = 1.0 / wavelength_m;
  const float v = at((kCos * x - kSin * y) * inv + shift, (kSin * x + kCos * y) * inv - shift);
  // The noise changes by about 2 per wavelength: one footprint spans 2 * footprint / wavelength of it.
  const auto edge = static_cast<float>(std::max(2.0 * footprint_m * inv, 1e-3));
  const float sharp = std::clamp((v - threshold) / edge + 0.5f, 0.0f, 1.0f);
  const float core = 0.55f + 0.45f * std::clamp((v - threshold) * (1.0f / 0.35f), 0.0f, 1.0f);
  return w >= 1.0f ? sharp * core : w * sharp * core + (1.0f - w) * speckle_mean(threshold);
}

inline float ValueNoise::speckle_mean(float threshold) const {
  const float k = std::clamp((threshold + 1.0f) * 0.5f * kCoverageSteps, 0.0f, static_cast<float>(kCoverageSteps));
  return speckle_mean_[static_cast<std::size_t>(k + 0.5f)];
}

inline float ValueNoise::coverage_above(float threshold) const {
  const float k = std::clamp((threshold + 1.0f) * 0.5f * kCoverageSteps, 0.0f, static_cast<float>(kCoverageSteps));
  return coverage_[static_cast<std::size_t>(k + 0.5f)];
}

}  // namespace armap::sim
