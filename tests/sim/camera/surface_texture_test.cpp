// The camera's textures: the pattern follows the material's name, the brightness its reflectivity,
// the seed varies them; every pattern has the contrast a corner detector needs near the lens, and
// what a coarse pixel sees is the fine texture's mean with its contrast filtered away (no aliasing).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "armap/sim/camera/surface_texture.hpp"
#include "armap/sim/camera/value_noise.hpp"
#include "armap/sim/common/random.hpp"

namespace armap::sim {
namespace {

struct Stats {
  double mean = 0, sd = 0;
};

// Luminance of the albedo at n random points of a floor (normal +z) within 20 m, at one footprint.
Stats sample(const SurfaceTextures& t, std::uint16_t material, double footprint_m, int n = 20000) {
  Random rng(99);
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p(rng.uniform(-10, 10), rng.uniform(-10, 10), 0.0);
    const Eigen::Vector3f a = t.albedo(material, p, Eigen::Vector3d::UnitZ(), footprint_m);
    const Eigen::Vector3d c = a.cast<double>();
    const double y = 0.2126 * c.x() + 0.7152 * c.y() + 0.0722 * c.z();
    sum += y;
    sum2 += y * y;
  }
  const double mean = sum / n;
  return {mean, std::sqrt(std::max(0.0, sum2 / n - mean * mean))};
}

const std::vector<Material> kMaterials = {
    {"ceiling_tile", 70}, {"carpet", 12},  {"paint", 80},  {"concrete", 45}, {"wood", 35},       {"metal", 60},
    {"brick", 30},        {"leaves", 38},  {"glass_dark", 8}, {"car_paint", 55}, {"door", 30}, {"asphalt", 10},
    {"terrazzo", 25},     {"mystery", 50}};

TEST(SurfaceTexture, ThePatternFollowsTheMaterialsName) {
  const std::vector<SurfacePattern> expected = {
      SurfacePattern::kTiles, SurfacePattern::kCarpet,  SurfacePattern::kPaint,    SurfacePattern::kConcrete,
      SurfacePattern::kWood,  SurfacePattern::kMetal,   SurfacePattern::kBrick,    SurfacePattern::kFoliage,
      SurfacePattern::kGlass, SurfacePattern::kPaint,   SurfacePattern::kWood,     SurfacePattern::kConcrete,
      SurfacePattern::kTiles, SurfacePattern::kPlain};
  for (std::size_t i = 0; i < kMaterials.size(); ++i) {
    EXPECT_EQ(style_for_material(kMaterials[i], 1).pattern, expected[i]) << kMaterials[i].name;
  }
  EXPECT_STREQ(to_string(SurfacePattern::kWood), "wood");
  EXPECT_DOUBLE_EQ(style_for_material({"ceiling_tile", 70}, 1).cell_m, 0.6);
}

TEST(SurfaceTexture, BrightnessFollowsReflectivityAndTheSeedVariesTheLook) {
  const double dark = style_for_material({"paint", 10}, 3).colour.mean();
  const double light = style_for_material({"paint", 80}, 3).colour.mean();
  EXPECT_GT(light, 4.0 * dark);
  EXPECT_LE(style_for_material({"light", 150}, 3).colour.maxCoeff(), 0.95f);  // retro-reflective: still an albedo
  const SurfaceTextures a(kMaterials, 7), b(kMaterials, 7), c(kMaterials, 8);
  const Eigen::Vector3d p(1.234, -5.678, 0.0), n = Eigen::Vector3d::UnitZ();
  int differ = 0;
  for (std::uint16_t m = 0; m < kMaterials.size(); ++m) {
    EXPECT_EQ(a.albedo(m, p, n, 0.002), b.albedo(m, p, n, 0.002)) << kMaterials[m].name;
    differ += (a.albedo(m, p, n, 0.002) - c.albedo(m, p, n, 0.002)).norm() > 1e-4f ? 1 : 0;
  }
  EXPECT_GE(differ, 12);
  EXPECT_EQ(a.albedo(200, p, n, 0.002), a.albedo(0, p, n, 0.002));  // an unknown index reads as the first
}

TEST(SurfaceTexture, EveryPatternHasContrastNearTheLensAndItsMeanFarAway) {
  const SurfaceTextures t(kMaterials, 1);
  for (std::uint16_t m = 0; m < kMaterials.size(); ++m) {
    const Stats near = sample(t, m, 0.002);  // a pixel of a full-size lens 2 m away
    const Stats far = sample(t, m, 0.5);     // a pixel of a quarter-size lens ~100 m away
    EXPECT_GT(near.sd, 0.08 * near.mean) << kMaterials[m].name << ": too flat for a corner detector";
    EXPECT_LT(far.sd, 0.6 * near.sd) << kMaterials[m].name << ": fine structure is not filtered away";
    EXPECT_NEAR(far.mean, near.mean, 0.12 * near.mean) << kMaterials[m].name << ": filtering changed the mean";
  }
}

TEST(SurfaceTexture, FaceCoordinatesAreTheTwoAxesAcrossTheNormal) {
  const Eigen::Vector3d p(1.0, 2.0, 3.0);
  EXPECT_EQ(face_coordinates(p, Eigen::Vector3d(0.1, 0.2, -0.97)), Eigen::Vector2d(1.0, 2.0));  // ceiling
  EXPECT_EQ(face_coordinates(p, Eigen::Vector3d(0.9, 0.3, 0.1)), Eigen::Vector2d(2.0, 3.0));    // wall facing x
  EXPECT_EQ(face_coordinates(p, Eigen::Vector3d(0.3, -0.9, 0.1)), Eigen::Vector2d(1.0, 3.0));   // wall facing y
}

TEST(ValueNoise, SmoothBoundedAndItsSpecklesAverageWhatTheTableSays) {
  const ValueNoise n(5);
  Random rng(3);
  double above = 0;
  const int samples = 40000;
  for (int i = 0; i < samples; ++i) {
    const double x = rng.uniform(-300, 300), y = rng.uniform(-300, 300);
    const float v = n.at(x, y);
    ASSERT_GE(v, -1.0f);
    ASSERT_LE(v, 1.0f);
    EXPECT_LT(std::abs(n.at(x + 1e-4, y) - v), 1e-3f);  // continuous
    above += static_cast<double>(n.speckle(x, y, 1.0, 0.4f, 1e-4, 0.0));
  }
  EXPECT_NEAR(above / samples, static_cast<double>(n.speckle_mean(0.4f)), 0.02);
  EXPECT_LT(n.speckle_mean(0.4f), n.coverage_above(0.4f));  // flecks are 0.55..1 inside
  EXPECT_GT(n.coverage_above(0.4f), 0.05f);
  EXPECT_LT(n.coverage_above(0.4f), 0.3f);
  // Too fine for the pixel: the mean coverage, whatever the point.
  EXPECT_FLOAT_EQ(n.speckle(1.3, 2.7, 0.01, 0.4f, 0.02, 0.0), n.speckle_mean(0.4f));
  EXPECT_FLOAT_EQ(band_weight(0.04, 0.01), 1.0f);
  EXPECT_FLOAT_EQ(band_weight(0.02, 0.01), 0.0f);
  EXPECT_FLOAT_EQ(band_weight(0.03, 0.01), 0.5f);
}

}  // namespace
}  // namespace armap::sim
