// The map metric on synthetic ground truth: three planes of a room corner sampled at 2 cm, and
// estimates offset along the normals by known amounts, so every figure is known in advance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "armap/eval/map_accuracy.hpp"
#include "armap/eval/trajectory.hpp"

namespace armap::eval {
namespace {

using V = Eigen::Vector3f;

struct Surface {
  std::vector<V> points, normals;
};

// A floor (z = 0) and two walls (x = 0, y = 0), each 4 x 4 m, sampled on a 2 cm grid.
Surface corner(float spacing = 0.02f) {
  Surface s;
  const int n = static_cast<int>(std::lround(4.0f / spacing));
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const float a = (i + 0.5f) * spacing, b = (j + 0.5f) * spacing;
      s.points.push_back({a, b, 0});
      s.normals.push_back({0, 0, 1});
      s.points.push_back({0, a, b});
      s.normals.push_back({1, 0, 0});
      s.points.push_back({a, 0, b});
      s.normals.push_back({0, 1, 0});
    }
  }
  return s;
}

// Random points on the three planes, away from their edges (so a point moved off its plane does not
// come near another one), each moved along its normal by offset(k) for the k-th point.
template <typename Offset>
std::vector<V> estimate_on_corner(std::size_t n, Offset offset, std::uint32_t seed = 7) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.8f, 3.5f);
  std::vector<V> out;
  for (std::size_t k = 0; k < n; ++k) {
    const float a = u(rng), b = u(rng), d = offset(k);
    switch (k % 3) {
      case 0: out.push_back({a, b, d}); break;
      case 1: out.push_back({d, a, b}); break;
      default: out.push_back({a, d, b}); break;
    }
  }
  return out;
}

TEST(MapAccuracy, KnownOffsetsGiveKnownMeanMedianRmsAndIgnoredShare) {
  const Surface s = corner();
  const GroundTruthSurface gt(s.points, s.normals);
  EXPECT_NEAR(gt.spacing_m(), 0.02, 1e-6);  // measured from the samples
  // 45 % at 1 cm, 45 % at 3 cm (either side of the plane), 10 % at 50 cm: ignored.
  const std::vector<V> est = estimate_on_corner(20000, [](std::size_t k) {
    const std::size_t c = k % 20;
    if (c < 2) return 0.5f;
    const float sign = (k / 3) % 2 ? 1.0f : -1.0f;
    return c < 11 ? 0.01f * sign : 0.03f * sign;
  });
  const MapAccuracy r = evaluate_map(gt, est, {});
  EXPECT_EQ(r.distance, MapDistance::kPointToPlane);
  EXPECT_EQ(r.stats.points, 20000u);
  EXPECT_EQ(r.stats.ignored, 2000u);
  EXPECT_NEAR(r.stats.ignored_fraction, 0.1, 1e-12);
  EXPECT_NEAR(r.stats.mean_m, 0.02, 1e-6);
  EXPECT_NEAR(r.stats.median_m, 0.02, 1e-6);  // the middle two are 1 cm and 3 cm
  EXPECT_NEAR(r.stats.rms_m, std::sqrt((0.01 * 0.01 + 0.03 * 0.03) / 2), 1e-6);
  EXPECT_NEAR(r.stats.max_m, 0.03, 1e-6);
  EXPECT_EQ(r.error_m.size(), est.size());
  EXPECT_TRUE(std::isinf(r.error_m[0]));  // k = 0 is a 50 cm point
  EXPECT_EQ(r.visible_samples, 0u);       // nothing visible given: completeness not measured
}

TEST(MapAccuracy, PointToPlaneHasNoSamplingFloorWhereNearestPointHas) {
  // Why point-to-plane (README): a perfect estimate between the 2 cm samples reads ~8 mm by
  // nearest point (the mean distance to a grid node) and ~0 to the plane.
  const Surface s = corner();
  const std::vector<V> perfect = estimate_on_corner(9000, [](std::size_t) { return 0.0f; });
  const GroundTruthSurface with_normals(s.points, s.normals);
  const GroundTruthSurface without(s.points, {});
  const MapAccuracy plane = evaluate_map(with_normals, perfect, {});
  const MapAccuracy nearest = evaluate_map(without, perfect, {});
  EXPECT_EQ(nearest.distance, MapDistance::kNearestPoint);
  EXPECT_LT(plane.stats.mean_m, 1e-6);
  EXPECT_NEAR(nearest.stats.mean_m, 0.00765, 0.0005);  // 0.3826 x spacing for a square grid
}

TEST(MapAccuracy, PastTheEdgeOfTheSurfaceTheDistanceIsEuclidean) {
  const Surface s = corner();
  const GroundTruthSurface gt(s.points, s.normals);
  // 10 cm beyond the floor's far edge (x = 4), in its plane: 10 cm from the surface, not 0.
  const std::vector<V> past = {V(4.1f, 2.0f, 0.0f)};
  const MapAccuracy r = evaluate_map(gt, past, {});
  EXPECT_NEAR(r.error_m[0], std::hypot(0.11, 0.01), 1e-5);  // to the nearest sample, (3.99, 1.99 or 2.01, 0)
}

TEST(MapAccuracy, CompletenessIsTheShareOfVisibleSamplesNearTheEstimate) {
  const Surface s = corner();
  const GroundTruthSurface gt(s.points, s.normals);
  // Visible: the floor. The estimate covers the half x < 2 densely (1 cm grid, off the samples).
  std::vector<V> floor, est;
  for (std::size_t i = 0; i < s.points.size(); i += 3) floor.push_back(s.points[i]);
  for (int i = 0; i < 200; ++i) {
    for (int j = 0; j < 400; ++j) est.push_back({0.005f + 0.01f * i, 0.005f + 0.01f * j, 0.0f});
  }
  const MapAccuracy r = evaluate_map(gt, est, floor);
  EXPECT_EQ(r.visible_samples, floor.size());
  // x < 2 plus the 5 cm fringe: samples up to x = 2.03 are within 5 cm of x = 1.995.
  EXPECT_NEAR(r.completeness, 102.0 / 200.0, 1e-9);
  // Moved 6 cm off the floor, nothing is within 5 cm any more.
  for (V& p : est) p.z() += 0.06f;
  EXPECT_EQ(evaluate_map(gt, est, floor).covered_samples, 0u);
}

// By range from the walk: samples along x, the walk at the origin, the first half covered.
TEST(MapAccuracy, CompletenessByRangeCountsTheSamplesNearTheWalk) {
  std::vector<V> visible;
  std::vector<std::uint8_t> covered;
  for (int i = 0; i < 40; ++i) {  // x = 0.5 .. 39.5 m
    visible.push_back({0.5f + static_cast<float>(i), 0.0f, 0.0f});
    covered.push_back(i < 20 ? 1 : 0);
  }
  const std::vector<V> walk = {V(0.0f, 0.0f, 0.0f), V(0.0f, 0.0f, std::numeric_limits<float>::quiet_NaN())};
  const std::vector<double> ranges = {10.0, 30.0};
  const auto bands = completeness_by_range(visible, covered, walk, ranges);
  ASSERT_EQ(bands.size(), 2u);
  EXPECT_EQ(bands[0].visible_samples, 10u);  // x <= 10
  EXPECT_EQ(bands[0].covered_samples, 10u);
  EXPECT_DOUBLE_EQ(bands[0].completeness, 1.0);
  EXPECT_EQ(bands[1].visible_samples, 30u);
  EXPECT_EQ(bands[1].covered_samples, 20u);
  EXPECT_NEAR(bands[1].completeness, 20.0 / 30.0, 1e-12);
  EXPECT_EQ(completeness_by_range(visible, covered, {}, ranges)[1].visible_samples, 0u);  // no walk: nothing
  covered.pop_back();
  EXPECT_THROW(completeness_by_range(visible, covered, walk, ranges), EvalError);
}

// evaluate_map's per-sample flags are what completeness_by_range takes.
TEST(MapAccuracy, VisibleCoveredFlagsMatchTheCount) {
  const Surface s = corner();
  const GroundTruthSurface gt(s.points, s.normals);
  std::vector<V> floor, est;
  for (std::size_t i = 0; i < s.points.size(); i += 3) floor.push_back(s.points[i]);
  for (int i = 0; i < 100; ++i) est.push_back({0.005f + 0.01f * i, 0.5f, 0.0f});
  const MapAccuracy r = evaluate_map(gt, est, floor);
  ASSERT_EQ(r.visible_covered.size(), floor.size());
  std::size_t n = 0;
  for (std::uint8_t c : r.visible_covered) n += c;
  EXPECT_EQ(n, r.covered_samples);
  EXPECT_GT(n, 0u);
}

TEST(MapAlignment, RemovesAKnownSmallMisalignment) {
  const Surface s = corner();
  const GroundTruthSurface gt(s.points, s.normals);
  const std::vector<V> perfect = estimate_on_corner(30000, [](std::size_t) { return 0.0f; });
  const Pose3d error = Pose3d::from_xyz_rpy({0.03, -0.02, 0.015}, 0.01, -0.008, 0.015);  // ~0.6-0.9 deg
  const std::vector<V> moved = transform_points(perfect, error);
  const double before = evaluate_map(gt, moved, {}).stats.mean_m;
  EXPECT_GT(before, 0.02);
  const MapAlignment a = align_map(gt, moved);
  EXPECT_TRUE(a.converged);
  const Pose3d residual = a.T_gt_est * error;
  EXPECT_LT(residual.translation().norm(), 2e-4);
  EXPECT_LT(rotation_angle_between(residual.rotation(), Eigen::Quaterniond::Identity()), 1e-4);
  EXPECT_LT(a.rms_after_m, 1e-3);
  EXPECT_GT(a.rms_before_m, 0.015);
  EXPECT_LT(evaluate_map(gt, transform_points(moved, a.T_gt_est), {}).stats.mean_m, 5e-4);
}

TEST(MapAccuracy, BadInputsAreClearErrors) {
  const Surface s = corner();
  std::vector<V> fewer_normals(s.normals.begin(), s.normals.end() - 1);
  EXPECT_THROW(GroundTruthSurface(s.points, fewer_normals), EvalError);
  EXPECT_THROW(GroundTruthSurface({}, {}), EvalError);
  const float nan = std::nanf("");
  EXPECT_THROW(GroundTruthSurface({V(nan, 0, 0)}, {}), EvalError);
  const GroundTruthSurface no_normals(s.points, {});
  const std::vector<V> est = estimate_on_corner(1000, [](std::size_t) { return 0.0f; });
  EXPECT_THROW(align_map(no_normals, est), EvalError);
  const GroundTruthSurface gt(s.points, s.normals);
  const std::vector<V> far_away = transform_points(est, Pose3d::from_xyz_rpy({20, 0, 0}, 0, 0, 0));
  try {
    align_map(gt, far_away);
    FAIL() << "no EvalError";
  } catch (const EvalError& e) {
    EXPECT_NE(std::string(e.what()).find("is the map in the ground truth's frame?"), std::string::npos);
  }
  MapAccuracyParams bad;
  bad.ignore_above_m = 0;
  EXPECT_THROW(evaluate_map(gt, est, {}, bad), EvalError);
  // Non-finite estimated points are skipped and marked NaN, not counted.
  const std::vector<V> with_nan = {V(1, 1, 0.01f), V(nan, 0, 0)};
  const MapAccuracy r = evaluate_map(gt, with_nan, {});
  EXPECT_EQ(r.stats.points, 1u);
  EXPECT_TRUE(std::isnan(r.error_m[1]));
}

}  // namespace
}  // namespace armap::eval
