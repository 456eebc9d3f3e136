// map_sharpness on synthetic surfaces whose thickness is known: Gaussian noise sigma along the
// normal gives a mean |residual| of sigma * sqrt(2/pi) (the mean of a half-normal), a copy of the
// surface displaced along its normal is thicker, and a line is never taken for a plane.
#include "armap/eval/map_sharpness.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

namespace armap::eval {
namespace {

// A floor and two walls, 4 x 4 m each, points on a 2 cm grid, noise sigma along each normal,
// moved by offset_m along it. The surfaces are more than a radius apart: where two planes meet a
// neighbourhood holds both, and that corner residual is the geometry's, not the noise's.
std::vector<Eigen::Vector3f> noisy_room(double sigma_m, std::uint32_t seed, double offset_m = 0.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma_m);
  std::vector<Eigen::Vector3f> pts;
  const auto f = [](double v) { return static_cast<float>(v); };
  for (double a = 0.0; a < 4.0; a += 0.02) {
    for (double b = 0.0; b < 4.0; b += 0.02) {
      pts.emplace_back(f(a), f(b), f(offset_m + noise(rng)));
      pts.emplace_back(f(a), f(5.0 + offset_m + noise(rng)), f(1.0 + b));
      pts.emplace_back(f(5.0 + offset_m + noise(rng)), f(a), f(1.0 + b));
    }
  }
  return pts;
}

TEST(MapSharpness, NoisyPlanesGiveTheHalfNormalMean) {
  for (const double sigma : {0.005, 0.01, 0.02}) {
    SCOPED_TRACE(sigma);
    const auto pts = noisy_room(sigma, 11);
    const SharpnessResult r = map_sharpness(pts);
    EXPECT_EQ(r.points, pts.size());
    EXPECT_GT(r.queries, 100'000u);
    EXPECT_GT(r.planes, r.queries * 99 / 100);
    const double expected = sigma * std::sqrt(2.0 / std::numbers::pi);
    // The fitted plane's own error (from ~150 neighbours) adds well under 5 %; 10 % is the bound.
    EXPECT_NEAR(r.mean_m, expected, 0.10 * expected);
    // Half-normal median 0.674 sigma, p90 1.645 sigma, rms sigma.
    EXPECT_NEAR(r.median_m, 0.674 * sigma, 0.15 * sigma);
    EXPECT_NEAR(r.p90_m, 1.645 * sigma, 0.25 * sigma);
    EXPECT_NEAR(r.rms_m, sigma, 0.25 * sigma);
  }
}

TEST(MapSharpness, AMisalignedCopyIsThicker) {
  const double sigma = 0.01;
  const auto once = noisy_room(sigma, 3);
  auto twice = once;
  const auto shifted = noisy_room(sigma, 4, 0.04);  // a 4 cm registration error, every surface
  twice.insert(twice.end(), shifted.begin(), shifted.end());
  const SharpnessResult a = map_sharpness(once);
  const SharpnessResult b = map_sharpness(twice);
  // Two layers 4 cm apart: the residual is about half the gap for every point.
  EXPECT_GT(b.mean_m, 2.0 * a.mean_m);
  EXPECT_NEAR(b.mean_m, 0.02, 0.006);

  // The same copy, well aligned (new noise, no offset), stays at the noise level.
  auto aligned = once;
  const auto again = noisy_room(sigma, 4);
  aligned.insert(aligned.end(), again.begin(), again.end());
  EXPECT_NEAR(map_sharpness(aligned).mean_m, a.mean_m, 0.1 * a.mean_m);
}

TEST(MapSharpness, ALineIsNotAPlane) {
  std::vector<Eigen::Vector3f> line;
  for (int i = 0; i < 2000; ++i) line.emplace_back(0.002f * static_cast<float>(i), 0.0f, 1.0f);
  const SharpnessResult r = map_sharpness(line);
  EXPECT_EQ(r.points, 2000u);
  EXPECT_EQ(r.planes, 0u);
  EXPECT_EQ(r.mean_m, 0.0);
}

TEST(MapSharpness, SubsamplesQueriesDeterministically) {
  const auto pts = noisy_room(0.01, 5);
  SharpnessParams p;
  p.max_queries = 5000;
  p.max_candidates = 512;
  const SharpnessResult a = map_sharpness(pts, p);
  const SharpnessResult b = map_sharpness(pts, p);
  EXPECT_LE(a.queries, 5000u);
  EXPECT_GE(a.queries, 4000u);
  EXPECT_EQ(a.mean_m, b.mean_m);
  EXPECT_EQ(a.planes, b.planes);
  // Fewer neighbours per plane: still the noise level, within 20 %.
  EXPECT_NEAR(a.mean_m, 0.01 * std::sqrt(2.0 / std::numbers::pi), 0.002);
}

TEST(MapSharpness, IgnoresNonFinitePointsAndRefusesBadParameters) {
  auto pts = noisy_room(0.01, 6);
  const std::size_t finite = pts.size();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  pts.emplace_back(nan, 0.0f, 0.0f);
  pts.emplace_back(std::numeric_limits<float>::infinity(), 0.0f, 0.0f);
  pts.emplace_back(1e30f, 0.0f, 0.0f);  // outside the grid's range
  const SharpnessResult r = map_sharpness(pts);
  EXPECT_EQ(r.points, finite);
  EXPECT_TRUE(std::isfinite(r.mean_m));
  EXPECT_EQ(map_sharpness({}).planes, 0u);

  SharpnessParams p;
  p.radius_m = 0;
  EXPECT_THROW(map_sharpness(pts, p), std::invalid_argument);
  p.radius_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(map_sharpness(pts, p), std::invalid_argument);
  p = {};
  p.min_neighbours = 2;
  EXPECT_THROW(map_sharpness(pts, p), std::invalid_argument);
  p = {};
  p.min_spread_fraction = 1.0;
  EXPECT_THROW(map_sharpness(pts, p), std::invalid_argument);
  p = {};
  p.max_queries = 0;
  EXPECT_THROW(map_sharpness(pts, p), std::invalid_argument);
}

}  // namespace
}  // namespace armap::eval
