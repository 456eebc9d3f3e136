// The update equations on hand-computed numbers, the threshold, the counting unit, determinism and
// hostile input.
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "armap/stable_map/map_fusion.hpp"

namespace armap::stable_map {
namespace {

using V = Eigen::Vector3f;

FusionParams one_metre(Policy policy) {
  FusionParams p;
  p.policy = policy;
  p.voxel_m = 1.0;
  p.tau = 0;
  p.free_space = false;
  p.ray_every = 1;  // every ray of every scan: the tests follow single rays
  p.ray_scan_every = 1;
  return p;
}

void expect_near(const V& a, const V& b) {
  EXPECT_NEAR(a.x(), b.x(), 1e-6f);
  EXPECT_NEAR(a.y(), b.y(), 1e-6f);
  EXPECT_NEAR(a.z(), b.z(), 1e-6f);
}

TEST(MapFusion, Eq9And10WeighEveryPointEquallyAcrossScans) {
  MapFusion map(one_metre(Policy::kStable));
  const std::vector<V> s1{{0.1f, 0.1f, 0.1f}, {0.3f, 0.1f, 0.1f}};
  const std::vector<V> s2{{0.5f, 0.4f, 0.1f}};
  map.add_scan(s1);
  map.add_scan(s2);
  const auto out = map.output();
  ASSERT_EQ(out.size(), 1u);
  // (2 * (0.2, 0.1, 0.1) + (0.5, 0.4, 0.1)) / 3
  expect_near(out[0].p, {0.3f, 0.2f, 0.1f});
  EXPECT_EQ(out[0].points, 3u);
  EXPECT_EQ(out[0].scans, 2u);
}

TEST(MapFusion, Eq8GivesTheOldMapPointTheWeightOfOnePoint) {
  MapFusion map(one_metre(Policy::kLoam));
  map.add_scan(std::vector<V>{{0.1f, 0.1f, 0.1f}, {0.3f, 0.1f, 0.1f}});
  map.add_scan(std::vector<V>{{0.5f, 0.4f, 0.1f}, {0.8f, 0.4f, 0.1f}});
  const auto out = map.output();
  ASSERT_EQ(out.size(), 1u);
  // ((0.2, 0.1, 0.1) + (0.5, 0.4, 0.1) + (0.8, 0.4, 0.1)) / 3
  expect_near(out[0].p, {0.5f, 0.3f, 0.1f});
  // The stable map on the same input: the mean of all four points.
  MapFusion stable(one_metre(Policy::kStable));
  stable.add_scan(std::vector<V>{{0.1f, 0.1f, 0.1f}, {0.3f, 0.1f, 0.1f}});
  stable.add_scan(std::vector<V>{{0.5f, 0.4f, 0.1f}, {0.8f, 0.4f, 0.1f}});
  expect_near(stable.output()[0].p, {0.425f, 0.25f, 0.1f});
}

TEST(MapFusion, TauKeepsOnlyVoxelsSeenMoreThanTauTimes) {
  FusionParams p = one_metre(Policy::kStable);
  p.count_unit = CountUnit::kPoints;
  p.tau = 2;
  MapFusion pts(p);
  pts.add_scan(std::vector<V>{{0.5f, 0.5f, 0.5f}, {0.6f, 0.5f, 0.5f}, {0.7f, 0.5f, 0.5f}, {1.5f, 0.5f, 0.5f}, {1.6f, 0.5f, 0.5f}});
  auto out = pts.output();
  ASSERT_EQ(out.size(), 1u);  // 3 points > 2; the second voxel's 2 are not
  EXPECT_EQ(out[0].points, 3u);
  EXPECT_TRUE(pts.keeps({0.1f, 0.1f, 0.1f}));
  EXPECT_FALSE(pts.keeps({1.1f, 0.1f, 0.1f}));
  EXPECT_FALSE(pts.keeps({5.0f, 5.0f, 5.0f}));

  // Counted in scans, the 3 points of one scan are one observation; three scans of one point pass.
  p.count_unit = CountUnit::kScans;
  MapFusion scans(p);
  scans.add_scan(std::vector<V>(10, V{0.5f, 0.5f, 0.5f}));
  for (int i = 0; i < 3; ++i) scans.add_scan(std::vector<V>{{1.5f, 0.5f, 0.5f}});
  out = scans.output();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].p.x(), 1.5f, 1e-6f);
  EXPECT_EQ(out[0].scans, 3u);
}

TEST(MapFusion, ARayThroughAVoxelAfterItsLastHitRemovesIt) {
  FusionParams p = one_metre(Policy::kStable);
  p.count_unit = CountUnit::kScans;
  p.free_space = true;
  p.free_margin_m = 1.5;
  p.free_min_scans = 2;
  MapFusion map(p);
  const std::vector<V> origin{{0.5f, 0.5f, 0.5f}};
  map.add_scan(std::vector<V>{{3.5f, 0.5f, 0.5f}}, origin);  // something at x = 3
  map.add_scan(std::vector<V>{{9.5f, 0.5f, 0.5f}}, origin);  // seen through once
  EXPECT_TRUE(map.keeps({3.5f, 0.5f, 0.5f}));
  map.add_scan(std::vector<V>{{9.5f, 0.5f, 0.5f}}, origin);  // twice: gone
  EXPECT_FALSE(map.keeps({3.5f, 0.5f, 0.5f}));
  EXPECT_TRUE(map.keeps({9.5f, 0.5f, 0.5f}));
  map.add_scan(std::vector<V>{{3.5f, 0.5f, 0.5f}}, origin);  // back again: the count restarts
  EXPECT_TRUE(map.keeps({3.5f, 0.5f, 0.5f}));
  // The last free_margin_m of a ray is no evidence: a ray ending 1.2 m beyond the voxel's near face
  // (its walk stops 0.3 m short of it) leaves it.
  map.add_scan(std::vector<V>{{4.2f, 0.5f, 0.5f}}, origin);
  map.add_scan(std::vector<V>{{4.2f, 0.5f, 0.5f}}, origin);
  EXPECT_TRUE(map.keeps({3.5f, 0.5f, 0.5f}));
}

TEST(MapFusion, TheMarginGrowsWithTheRayWhenAskedTo) {
  FusionParams p = one_metre(Policy::kStable);
  p.count_unit = CountUnit::kScans;
  p.free_space = true;
  p.free_margin_m = 1.5;
  p.free_min_scans = 1;
  p.free_inflate = false;
  MapFusion fixed(p);
  p.free_margin_per_m = 0.7;  // 1.5 + 0.7 * 9 m = 7.8 m: the walk stops at x = 1.7, short of x = 3
  MapFusion growing(p);
  const std::vector<V> origin{{0.5f, 0.5f, 0.5f}};
  for (MapFusion* m : {&fixed, &growing}) {
    m->add_scan(std::vector<V>{{3.5f, 0.5f, 0.5f}}, origin);
    m->add_scan(std::vector<V>{{9.5f, 0.5f, 0.5f}}, origin);
  }
  EXPECT_FALSE(fixed.keeps({3.5f, 0.5f, 0.5f}));
  EXPECT_TRUE(growing.keeps({3.5f, 0.5f, 0.5f}));
}

TEST(MapFusion, StitchKeepsEveryPointOrOnePerCell) {
  FusionParams p = one_metre(Policy::kStitch);
  MapFusion all(p);
  const std::vector<V> s{{0.1f, 0.1f, 0.1f}, {0.2f, 0.1f, 0.1f}, {1.2f, 0.1f, 0.1f}};
  all.add_scan(s);
  EXPECT_EQ(all.output().size(), 3u);
  p.stitch_grid_m = 1.0;
  MapFusion grid(p);
  grid.add_scan(s);
  const auto out = grid.output();
  ASSERT_EQ(out.size(), 2u);
  expect_near(out[0].p, s[0]);  // the first point of its cell
}

TEST(MapFusion, SameInputGivesTheSameMap) {
  auto run = [] {
    FusionParams p;
    p.tau = 1;
    MapFusion map(p);
    std::vector<V> pts;
    for (int s = 0; s < 20; ++s) {
      pts.clear();
      for (int i = 0; i < 5000; ++i) {
        const float a = 0.001f * static_cast<float>(i * 7 + s * 13);
        pts.emplace_back(3.0f * std::cos(a), 3.0f * std::sin(a), 0.01f * static_cast<float>((i * 31) % 200));
      }
      map.add_scan(pts, std::vector<V>{{0.0f, 0.0f, 1.0f}});
    }
    return map.output();
  };
  const auto a = run(), b = run();
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 100u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].p, b[i].p);
    ASSERT_EQ(a[i].points, b[i].points);
  }
}

TEST(MapFusion, NonFiniteAndHugePointsAreIgnored) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  for (const Policy policy : {Policy::kStitch, Policy::kLoam, Policy::kStable}) {
    FusionParams p = one_metre(policy);
    p.free_space = true;
    MapFusion map(p);
    const std::vector<V> s{{nan, 0, 0}, {0, inf, 0}, {0, 0, -inf}, {1e7f, 0, 0}, {0, -6000.0f, 0}, {0.5f, 0.5f, 0.5f}};
    const std::vector<V> origins{{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {nan, 0, 0}, {1e30f, 0, 0}};
    map.add_scan(s, origins);
    map.add_scan(s, std::vector<V>{{nan, nan, nan}});
    EXPECT_EQ(map.stats().points_rejected, 10u) << policy_name(policy);
    EXPECT_EQ(map.output().size(), policy == Policy::kStitch ? 2u : 1u);
    EXPECT_FALSE(map.keeps({nan, 0, 0}));
    EXPECT_THROW(map.add_scan(s, std::vector<V>(2, V::Zero())), std::invalid_argument);
  }
}

TEST(MapFusion, InvalidParametersThrow) {
  auto bad = [](auto edit) {
    FusionParams p;
    edit(p);
    EXPECT_THROW(MapFusion{p}, std::invalid_argument);
  };
  bad([](FusionParams& p) { p.voxel_m = 0.0; });
  bad([](FusionParams& p) { p.voxel_m = std::nan(""); });
  bad([](FusionParams& p) { p.voxel_m = -0.05; });
  bad([](FusionParams& p) { p.stitch_grid_m = 0.001; });
  bad([](FusionParams& p) { p.free_margin_m = -1.0; });
  bad([](FusionParams& p) { p.free_margin_m = std::numeric_limits<double>::infinity(); });
  bad([](FusionParams& p) { p.free_min_scans = 0; });
  bad([](FusionParams& p) { p.ray_every = 0; });
  bad([](FusionParams& p) { p.ray_scan_every = 0; });
  bad([](FusionParams& p) { p.free_margin_per_m = -0.1; });
  bad([](FusionParams& p) { p.free_margin_per_m = 1.0; });
  bad([](FusionParams& p) { p.max_voxels = 0; });
  bad([](FusionParams& p) { p.policy = static_cast<Policy>(7); });
  bad([](FusionParams& p) { p.count_unit = static_cast<CountUnit>(7); });
}

TEST(MapFusion, NewVoxelsBeyondTheLimitAreDroppedAndCounted) {
  FusionParams p = one_metre(Policy::kStable);
  p.max_voxels = 2;
  MapFusion map(p);
  map.add_scan(std::vector<V>{{0.5f, 0, 0}, {1.5f, 0, 0}, {2.5f, 0, 0}, {0.6f, 0, 0}});
  EXPECT_EQ(map.voxels(), 2u);
  EXPECT_EQ(map.stats().points_dropped, 1u);
}

}  // namespace
}  // namespace armap::stable_map
