// The free-space walk against an exact reference: every voxel a ray's segment enters (slab test on
// the voxel's box) gets evidence and no other, whether the walk jumps over empty 8^3 blocks or
// steps voxel by voxel; and the ray subsampling (ray_every, ray_scan_every) casts the rays it says.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "armap/stable_map/map_fusion.hpp"

namespace armap::stable_map {
namespace {

using V = Eigen::Vector3f;

// Length of the part of segment a + t (b - a), t in [0, 1], inside the box [lo, lo + size]^3.
double inside_length(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& lo, double size) {
  double t0 = 0.0, t1 = 1.0;
  const Eigen::Vector3d d = b - a;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (a[k] < lo[k] || a[k] > lo[k] + size) return 0.0;
      continue;
    }
    double ta = (lo[k] - a[k]) / d[k], tb = (lo[k] + size - a[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t1 > t0 ? (t1 - t0) * d.norm() : 0.0;
}

FusionParams any_pass(double voxel_m) {
  FusionParams p;
  p.voxel_m = voxel_m;
  p.count_unit = CountUnit::kScans;
  p.tau = 0;
  p.free_space = true;
  p.free_min_scans = 1;
  p.free_radius_m = 0.0;  // anywhere in the voxel
  p.free_inflate = false;
  p.free_margin_m = 0.5;
  p.ray_every = 1;
  p.ray_scan_every = 1;
  return p;
}

TEST(FreeSpaceWalk, EveryVoxelTheSegmentEntersAndNoOther) {
  for (const double voxel : {0.05, 0.1, 0.37}) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> box(-4.0f, 4.0f), unit(-1.0f, 1.0f);
    // Scan 1: scattered voxels (most 8^3 blocks empty, some with a few voxels, across the origin's
    // negative and positive cells).
    std::vector<V> scattered;
    for (int i = 0; i < 3000; ++i) scattered.emplace_back(box(rng), box(rng), box(rng));
    // Scan 2: rays from inside the box to points 30-40 m away (their voxels far from scan 1's).
    std::vector<V> ends, origins;
    for (int i = 0; i < 600; ++i) {
      const V o(box(rng), box(rng), box(rng));
      V dir(unit(rng), unit(rng), unit(rng));
      if (i % 10 == 0) dir = V(1.0f, 0.0f, 0.0f) * (i % 20 == 0 ? 1.0f : -1.0f);  // axis-aligned rays too
      dir.normalize();
      origins.push_back(o);
      ends.push_back(o + (30.0f + 10.0f * std::abs(unit(rng))) * dir);
    }
    MapFusion map(any_pass(voxel));
    map.add_scan(scattered);
    map.add_scan(ends, origins);
    std::size_t removed = 0, checked = 0;
    for (const V& q : scattered) {
      const Eigen::Vector3d lo = (q.cast<double>() / voxel).array().floor().matrix() * voxel;
      double longest = 0.0;
      for (std::size_t r = 0; r < ends.size(); ++r) {
        const Eigen::Vector3d o = origins[r].cast<double>(), e = ends[r].cast<double>();
        const Eigen::Vector3d stop = e - 0.5 * (e - o).normalized();  // free_margin_m short of the end
        longest = std::max(longest, inside_length(o, stop, lo, voxel));
      }
      // Rays that clip a corner or edge by float noise are not judged.
      if (longest > 0.0 && longest < 1e-3 * voxel) continue;
      ++checked;
      const bool entered = longest > 0.0;
      removed += entered;
      EXPECT_EQ(map.keeps(q), !entered) << "voxel " << voxel << " at " << q.transpose();
    }
    EXPECT_GT(removed, 30u) << voxel;  // the test sees rays cross voxels, not only empty space
    EXPECT_GT(checked, 2900u) << voxel;
    EXPECT_GT(map.stats().block_skips, 0u) << voxel;
  }
}

// One voxel at x = 3 (1 m voxels) and rays through it from x = 0.5 to x = 9.5.
struct Corridor {
  explicit Corridor(FusionParams p) : map(p) { map.add_scan(std::vector<V>{{3.5f, 0.5f, 0.5f}}, origin); }
  void look_through(std::size_t rays_before) {
    // `rays_before` points that end next to the origin (no evidence), then the one through x = 3.
    std::vector<V> pts(rays_before, V{0.9f, 0.5f, 0.5f});
    pts.push_back({9.5f, 0.5f, 0.5f});
    map.add_scan(pts, std::vector<V>(pts.size(), origin[0]));
  }
  std::vector<V> origin{{0.5f, 0.5f, 0.5f}};
  MapFusion map;
};

TEST(FreeSpaceWalk, OnlyEveryRayScanEveryThScanCastsRays) {
  FusionParams p = any_pass(1.0);
  p.free_min_scans = 2;
  p.ray_scan_every = 2;
  Corridor c(p);       // scan 1 casts (its own hit gives no evidence)
  c.look_through(0);   // scan 2: no rays
  c.look_through(0);   // scan 3: the first evidence
  EXPECT_TRUE(c.map.keeps({3.5f, 0.5f, 0.5f}));
  c.look_through(0);   // scan 4: no rays
  EXPECT_TRUE(c.map.keeps({3.5f, 0.5f, 0.5f}));
  c.look_through(0);   // scan 5: the second
  EXPECT_FALSE(c.map.keeps({3.5f, 0.5f, 0.5f}));
  EXPECT_EQ(c.map.stats().scans, 5u);
}

TEST(FreeSpaceWalk, RayEveryTurnsThroughEveryPointIndex) {
  FusionParams p = any_pass(1.0);
  p.free_min_scans = 2;
  p.ray_every = 2;
  Corridor c(p);
  // The ray through the voxel is point 1 of 2: scan 2 casts point 1 (scan 1 cast point 0), scan 3
  // point 0 again, scan 4 point 1.
  c.look_through(1);
  EXPECT_TRUE(c.map.keeps({3.5f, 0.5f, 0.5f}));
  c.look_through(1);
  EXPECT_TRUE(c.map.keeps({3.5f, 0.5f, 0.5f}));  // point 0 only: no second evidence
  c.look_through(1);
  EXPECT_FALSE(c.map.keeps({3.5f, 0.5f, 0.5f}));
}

TEST(FreeSpaceWalk, InflationSparesAVoxelNextToWhatTheSameScanHit) {
  FusionParams p = any_pass(1.0);
  p.free_inflate = true;
  MapFusion map(p);
  const std::vector<V> origin{{0.5f, 0.5f, 0.5f}};
  map.add_scan(std::vector<V>{{3.5f, 0.5f, 0.5f}, {6.5f, 0.5f, 0.5f}}, origin);
  // A ray through both voxels while the same scan hits next to the first (y = 1): the first is
  // spared, the second is not.
  map.add_scan(std::vector<V>{{9.5f, 0.5f, 0.5f}, {3.5f, 1.5f, 0.5f}}, std::vector<V>{origin[0], {3.5f, 9.0f, 0.5f}});
  EXPECT_TRUE(map.keeps({3.5f, 0.5f, 0.5f}));
  EXPECT_FALSE(map.keeps({6.5f, 0.5f, 0.5f}));
}

}  // namespace
}  // namespace armap::stable_map
