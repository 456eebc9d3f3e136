// FeatureExtractor on synthetic rings whose answers follow from the geometry (synthetic_ring.hpp):
// corners, an isolated outlier, a pole in front of a wall, a wall seen at grazing incidence,
// missing returns, hostile points, and input order.
#include "armap/features/feature_extractor.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <tuple>

#include "synthetic_ring.hpp"

namespace armap::features {
namespace {

using test::add_ring;
using test::Circle;
using test::dist2d;
using test::kDeg;
using test::Segment;
using test::World2d;

Scan make_scan(std::vector<LidarPoint> points) {
  Scan s;
  s.points = std::move(points);
  s.complete = true;
  return s;
}

// Two walls meeting at (4, 3): x = 4 (y <= 3) and y = 3 (x <= 4), a convex-to-the-lidar corner
// seen from inside at 5 m.
World2d corner_world() { return {{{4, -6, 4, 3}, {4, 3, -6, 3}}, {}}; }

TEST(FeatureExtractor, CornerGivesEdgeAtCornerAndPlanarsOnWalls) {
  Scan scan = make_scan({});
  add_ring(corner_world(), -40.0, 100.0, scan.points);
  FeatureExtractor fx;
  ScanFeatures f;
  fx.extract(scan, f);
  ASSERT_GE(f.edges.size(), 1u);
  // The corner's c1 ~ (sum of the 5 offsets on each side) / (10 * 5 m) ~ 0.01 > alpha_e only
  // within a few samples of it: one azimuth step is 1.7 cm at 5 m, so every edge is within 10 cm.
  for (const LidarPoint& p : f.edges) EXPECT_LT(dist2d(p, 4, 3), 0.10) << p.x << " " << p.y;
  EXPECT_LT(std::min_element(f.edges.begin(), f.edges.end(),
                             [](const LidarPoint& a, const LidarPoint& b) { return dist2d(a, 4, 3) < dist2d(b, 4, 3); })
                ->x,
            4.01f);
  // Noise-free walls are planar everywhere outside the corner's neighbourhood (5 samples a side).
  ASSERT_GE(f.planars.size(), 20u);
  for (const LidarPoint& p : f.planars) {
    EXPECT_GT(dist2d(p, 4, 3), 0.05);
    EXPECT_TRUE(std::fabs(p.x - 4.0f) < 1e-3f || std::fabs(p.y - 3.0f) < 1e-3f);
  }
  EXPECT_EQ(f.counts.edges, f.edges.size());
  EXPECT_EQ(f.counts.planars, f.planars.size());
  EXPECT_EQ(f.counts.points, scan.points.size());
}

TEST(FeatureExtractor, CornerWithOneCentimetreNoiseStillFindsTheCorner) {
  Scan scan = make_scan({});
  add_ring(corner_world(), -40.0, 100.0, scan.points, 0, 0.01, 7);
  FeatureParams params;
  params.max_edges_per_sector = 1;
  FeatureExtractor fx(params);
  ScanFeatures f;
  fx.extract(scan, f);
  // The corner is the strongest edge of its sector: 1 cm noise gives c1 ~ 1e-3 on a wall (the
  // point's own noise x 10 / (10 x 5 m)), the corner ~1e-2.
  bool corner = false;
  for (const LidarPoint& p : f.edges) corner = corner || dist2d(p, 4, 3) < 0.10;
  EXPECT_TRUE(corner);
}

TEST(FeatureExtractor, RangeNoiseOnANearWallIsNotAnEdge) {
  // A wall 1.5 m away with 1 cm range noise: c1 ~ 1.05 sigma / range = 0.007 per point, above
  // alpha_e = 0.005 for half the points. The mean-offset floor (4 sigma = 4 cm) rejects them:
  // a Gaussian exceeds 3.8 sigma with p = 1.4e-4, i.e. ~0.04 false edges expected in 300 points.
  const World2d wall{{{1.5, -6, 1.5, 6}}, {}};
  Scan scan = make_scan({});
  add_ring(wall, -30.0, 30.0, scan.points, 0, 0.01, 11);
  ScanFeatures f;
  FeatureExtractor().extract(scan, f);
  EXPECT_TRUE(f.edges.empty());
  FeatureParams paper_only;
  paper_only.min_edge_offset_m = 0.0;
  FeatureExtractor(paper_only).extract(scan, f);
  EXPECT_GT(f.edges.size(), 10u);  // the sector cap (6 x 4) bounds it from above
}

TEST(FeatureExtractor, IsolatedOutlierIsRejected) {
  const World2d wall{{{4, -6, 4, 6}}, {}};
  Scan scan = make_scan({});
  add_ring(wall, -30.0, 30.0, scan.points);
  // One return 0.2 m short of the wall: 0.2 / 4 = 0.05 > r1 = 0.014 to both neighbours, and below
  // gamma1 = 0.33, so it is the outlier case, not a depth discontinuity.
  const std::size_t mid = scan.points.size() / 2;
  const float scale =
      (std::hypot(scan.points[mid].x, scan.points[mid].y) - 0.2f) / std::hypot(scan.points[mid].x, scan.points[mid].y);
  scan.points[mid].x *= scale;
  scan.points[mid].y *= scale;
  std::vector<PointClass> classes;
  FeatureExtractor fx;
  ScanFeatures f;
  fx.extract(scan, f, &classes);
  EXPECT_EQ(classes[mid], PointClass::kOutlier);
  EXPECT_EQ(f.counts.outliers, 1u);
  EXPECT_TRUE(f.edges.empty());
  // Without the filters, c1 alone (plain LOAM) takes the outlier as an edge.
  FeatureParams plain;
  plain.use_filters = false;
  plain.use_curve_angle = false;
  FeatureExtractor(plain).extract(scan, f, &classes);
  EXPECT_EQ(classes[mid], PointClass::kEdge);
}

TEST(FeatureExtractor, WallPointsBehindAPoleAreDepthDiscontinuities) {
  // A pole of 5 cm radius 2 m in front of a wall at 6 m.
  const World2d world{{{6, -8, 6, 8}}, {{3, 0, 0.05}}};
  Scan scan = make_scan({});
  add_ring(world, -30.0, 30.0, scan.points);
  std::vector<PointClass> classes;
  FeatureExtractor fx;
  ScanFeatures f;
  fx.extract(scan, f, &classes);
  // The wall returns next to the pole's silhouette, on both sides.
  std::vector<std::size_t> wall_next_to_pole;
  for (std::size_t i = 0; i + 1 < scan.points.size(); ++i) {
    const bool a_wall = scan.points[i].x > 5.9f, b_wall = scan.points[i + 1].x > 5.9f;
    if (a_wall && !b_wall) wall_next_to_pole.push_back(i);
    if (!a_wall && b_wall) wall_next_to_pole.push_back(i + 1);
  }
  ASSERT_EQ(wall_next_to_pole.size(), 2u);
  for (std::size_t i : wall_next_to_pole) EXPECT_EQ(classes[i], PointClass::kDepthDiscontinuity) << i;
  EXPECT_GE(f.counts.depth_discontinuities, 2u * 6u);  // the jump point and 5 beyond it, per side
  for (const LidarPoint& p : f.edges) EXPECT_LT(p.x, 5.9f) << "edge on the wall at y = " << p.y;
  // Without the filters the shadow boundary on the wall is taken as an edge.
  FeatureParams no_filters;
  no_filters.use_filters = false;
  FeatureExtractor(no_filters).extract(scan, f, &classes);
  bool wall_edge = false;
  for (const LidarPoint& p : f.edges) wall_edge = wall_edge || p.x > 5.9f;
  EXPECT_TRUE(wall_edge);
}

TEST(FeatureExtractor, GrazingWallIsRejectedWhereReturnsSpreadBeyondR1) {
  // Wall y = 0.5 seen along its length: at azimuth a the beam meets it at angle a, and
  // neighbouring returns are ~ range * 0.2 deg / sin(a) apart, so |dp| / |p| > r1 = 0.014 where
  // sin(a) < 0.0035 / 0.014, i.e. a < 14.5 deg.
  const World2d world{{{0.3, 0.5, 60, 0.5}}, {}};
  Scan scan = make_scan({});
  add_ring(world, 1.0, 60.0, scan.points);
  std::vector<PointClass> classes;
  FeatureExtractor fx;
  ScanFeatures f;
  fx.extract(scan, f, &classes);
  std::size_t grazing = 0, grazing_rejected = 0;
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    const double a = static_cast<double>(std::atan2(scan.points[i].y, scan.points[i].x)) / kDeg;
    if (a > 3.0 && a < 12.0) {  // away from the range limit at the far end and from 14.5 deg
      ++grazing;
      grazing_rejected += classes[i] == PointClass::kOutlier;
    }
    if (a > 17.0) {
      EXPECT_NE(classes[i], PointClass::kOutlier) << a;
    }
    if (a < 14.0) {
      EXPECT_NE(classes[i], PointClass::kEdge) << a;
      EXPECT_NE(classes[i], PointClass::kPlanar) << a;
    }
  }
  ASSERT_GT(grazing, 20u);
  EXPECT_EQ(grazing_rejected, grazing);
}

TEST(FeatureExtractor, MissingReturnsInsideANeighbourhoodAreOccluded) {
  const World2d wall{{{4, -6, 4, 6}}, {}};
  Scan scan = make_scan({});
  // Firings 100..102 give no return: a 0.8 deg gap, above theta2 = 0.57 deg and below the 1 deg
  // neighbour limit, so the neighbourhoods across it exist but are flagged.
  add_ring(wall, -30.0, 30.0, scan.points, 0, 0.0, 1, {100, 101, 102});
  std::vector<PointClass> classes;
  FeatureExtractor fx;
  ScanFeatures f;
  fx.extract(scan, f, &classes);
  // Returns 0..99 then 103..: positions 95..99 and 100..104 of the point list have the gap in
  // their window (5 a side).
  for (std::size_t i = 95; i < 105; ++i) EXPECT_EQ(classes[i], PointClass::kOccluded) << i;
  EXPECT_NE(classes[94], PointClass::kOccluded);
  EXPECT_NE(classes[105], PointClass::kOccluded);
  EXPECT_EQ(f.counts.occluded, 10u);
}

TEST(FeatureExtractor, GapsBreakNeighbourhoods) {
  // A wall at 4 m, 10 deg without returns (an open door onto nothing), then a wall at 4.2 m.
  const World2d world{{{4, -6, 4, 0}, {4.2, 0.75, 4.2, 6}}, {}};
  Scan scan = make_scan({});
  add_ring(world, -30.0, 30.0, scan.points);
  std::size_t first_after_gap = 0;
  for (std::size_t i = 1; i < scan.points.size(); ++i) {
    if (scan.points[i].dt_ns - scan.points[i - 1].dt_ns > 2 * test::kStepNs) first_after_gap = i;
  }
  ASSERT_GT(first_after_gap, 10u);
  std::vector<PointClass> classes;
  FeatureExtractor fx;
  ScanFeatures f;
  fx.extract(scan, f, &classes);
  // The 5 returns each side of the gap have no full neighbourhood: not classified, not features.
  for (std::size_t i = first_after_gap - 5; i < first_after_gap + 5; ++i) {
    EXPECT_EQ(classes[i], PointClass::kUnused) << i;
  }
  EXPECT_TRUE(f.edges.empty());
  // With LOAM's index neighbours and no filters the two walls 10 deg apart become neighbours
  // and the returns at the gap are taken as edges.
  FeatureParams index_neighbours;
  index_neighbours.max_neighbour_gap_rad = std::numbers::pi;
  index_neighbours.use_filters = false;
  index_neighbours.use_curve_angle = false;
  FeatureExtractor(index_neighbours).extract(scan, f, &classes);
  EXPECT_FALSE(f.edges.empty());
}

TEST(FeatureExtractor, EmptyShortAndHostileInputNeverCrashOrGiveNaN) {
  FeatureExtractor fx;
  ScanFeatures f;
  std::vector<PointClass> classes;
  fx.extract(make_scan({}), f, &classes);
  EXPECT_TRUE(f.edges.empty() && f.planars.empty() && classes.empty());
  EXPECT_EQ(f.counts.points, 0u);

  Scan scan = make_scan({});
  add_ring(corner_world(), -40.0, 100.0, scan.points, 0);
  add_ring(corner_world(), 10.0, 10.8, scan.points, 1);  // a ring of 4 returns
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  std::vector<LidarPoint> bad(8);
  bad[0].x = nan;
  bad[1].y = inf;
  bad[2].z = -inf;
  bad[3] = {};                                 // the origin: range 0
  bad[4].x = 1e30f;                            // beyond max range, and its square overflows float
  bad[5].x = 3.0f, bad[5].ring = 65535;        // ring out of range
  bad[6].x = 3.0f, bad[6].return_index = 200;  // not a return index
  bad[7].x = 3.0f, bad[7].dt_ns = std::numeric_limits<std::int32_t>::min();  // valid, odd time
  const std::size_t ring0 = 700;                                             // 140 deg / 0.2
  for (std::size_t i = 0; i < bad.size(); ++i) {
    scan.points.insert(scan.points.begin() + static_cast<std::ptrdiff_t>(ring0 / 2 + 7 * i), bad[i]);
  }
  // Duplicates: two identical returns in a row (c2 has no direction there).
  scan.points.push_back(scan.points[10]);
  scan.points.push_back(scan.points[10]);
  fx.extract(scan, f, &classes);
  ASSERT_EQ(classes.size(), scan.points.size());
  for (const auto* v : {&f.edges, &f.planars}) {
    for (const LidarPoint& p : *v) EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
  }
  EXPECT_EQ(f.counts.invalid, 7u);  // bad[0..6]
  std::uint32_t sum = 0;
  for (PointClass c : classes) sum += c == PointClass::kInvalid;
  EXPECT_EQ(sum, 7u);
  EXPECT_GE(f.edges.size(), 1u);  // the corner is still found
}

TEST(FeatureExtractor, OutputDoesNotDependOnInputOrder) {
  // 16 rings of the same walls (as a tilted scanner would see them, each ring its own range
  // offset), emitted block-major like the RS-16 driver, then shuffled.
  Scan ordered = make_scan({});
  std::vector<std::vector<LidarPoint>> rings(16);
  for (std::uint16_t r = 0; r < 16; ++r) {
    const World2d w{{{4.0 + 0.05 * r, -6, 4.0 + 0.05 * r, 3}, {4.0 + 0.05 * r, 3, -6, 3}}, {{2, -1, 0.1}}};
    add_ring(w, -40.0, 100.0, rings[r], r, 0.01, 100u + r);
  }
  for (std::size_t i = 0;; ++i) {
    bool any = false;
    for (auto& ring : rings) {
      if (i < ring.size()) {
        ordered.points.push_back(ring[i]);
        any = true;
      }
    }
    if (!any) break;
  }
  Scan shuffled = ordered;
  std::vector<std::size_t> perm(shuffled.points.size());
  for (std::size_t i = 0; i < perm.size(); ++i) perm[i] = i;
  std::shuffle(perm.begin(), perm.end(), std::mt19937(3));
  for (std::size_t i = 0; i < perm.size(); ++i) shuffled.points[i] = ordered.points[perm[i]];

  FeatureExtractor fx;
  ScanFeatures a, b, c;
  std::vector<PointClass> ca, cb;
  fx.extract(ordered, a, &ca);
  fx.extract(shuffled, b, &cb);
  fx.extract(ordered, c);
  ASSERT_GT(a.edges.size(), 16u);
  ASSERT_GT(a.planars.size(), 16u * 10u);
  const auto same = [](const std::vector<LidarPoint>& u, const std::vector<LidarPoint>& v) {
    if (u.size() != v.size()) return false;
    for (std::size_t i = 0; i < u.size(); ++i) {
      if (std::tie(u[i].x, u[i].y, u[i].z, u[i].dt_ns, u[i].ring) !=
          std::tie(v[i].x, v[i].y, v[i].z, v[i].dt_ns, v[i].ring))
        return false;
    }
    return true;
  };
  EXPECT_TRUE(same(a.edges, b.edges));
  EXPECT_TRUE(same(a.planars, b.planars));
  EXPECT_TRUE(same(a.edges, c.edges));
  for (std::size_t i = 0; i < perm.size(); ++i) EXPECT_EQ(cb[i], ca[perm[i]]) << i;
  // Features keep every field: time, ring and lidar come through for de-skewing.
  for (const LidarPoint& p : a.edges) EXPECT_EQ(p.dt_ns % test::kStepNs, 0);
}

TEST(FeatureExtractor, AtMostTheSectorLimitPerRingSector) {
  Scan scan = make_scan({});
  add_ring(corner_world(), -40.0, 100.0, scan.points, 0, 0.01, 5);
  FeatureParams p;
  p.sectors_per_ring = 1;
  p.max_edges_per_sector = 2;
  p.max_planars_per_sector = 7;
  p.alpha_edge = 0.0;  // every point is an edge candidate: the limit decides
  p.min_edge_offset_m = 0.0;
  ScanFeatures f;
  FeatureExtractor(p).extract(scan, f);
  EXPECT_EQ(f.edges.size(), 2u);
  EXPECT_LE(f.planars.size(), 7u);
}

TEST(FeatureExtractor, RejectsUnusableParameters) {
  const auto bad = [](auto change) {
    FeatureParams p;
    change(p);
    EXPECT_THROW(FeatureExtractor{p}, std::invalid_argument);
  };
  bad([](FeatureParams& p) { p.neighbours_per_side = 0; });
  bad([](FeatureParams& p) { p.sectors_per_ring = 0; });
  bad([](FeatureParams& p) { p.alpha_edge = std::numeric_limits<double>::quiet_NaN(); });
  bad([](FeatureParams& p) { p.min_range_m = 5, p.max_range_m = 1; });
  bad([](FeatureParams& p) { p.max_neighbour_gap_rad = 0; });
  bad([](FeatureParams& p) { p.max_edges_per_sector = -1; });
  EXPECT_NO_THROW(FeatureExtractor{});
}

}  // namespace
}  // namespace armap::features
