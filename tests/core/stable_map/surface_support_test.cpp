// Surface support (surface_support.hpp): a low-count voxel on the plane of well-seen voxels is
// kept; one floating above it (a foot over the floor), one with no neighbours, one beside a line
// (an edge gives no plane) and one beside a thick blob (not a surface) are dropped; through
// MapFusion, the wall at range that tau alone loses.
#include <cstdint>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "armap/stable_map/map_fusion.hpp"
#include "armap/stable_map/surface_support.hpp"

namespace armap::stable_map {
namespace {

using V = Eigen::Vector3f;

// The geometric tests: no time span asked (their points carry no scan numbers).
FusionParams support_params() {
  FusionParams p;
  p.voxel_m = 0.05;
  p.support_radius_voxels = 2;
  p.support_min_span_scans = 0;
  return p;
}

MapPoint counted(const V& p, std::uint64_t order) { return MapPoint{p, 5, 5, V::Zero(), order, false}; }
MapPoint low(const V& p, std::uint64_t order) { return MapPoint{p, 1, 1, V::Zero(), order, true}; }

// A 1 m x 1 m floor at z = 0.01 of well-seen voxel centroids, 5 cm apart.
std::vector<MapPoint> floor_points() {
  std::vector<MapPoint> map;
  std::uint64_t order = 0;
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 20; ++j) map.push_back(counted(V(0.025f + 0.05f * i, 0.025f + 0.05f * j, 0.01f), order++));
  }
  return map;
}

TEST(SurfaceSupport, KeepsALowCountVoxelOnThePlaneAndDropsOneAboveIt) {
  std::vector<MapPoint> map = floor_points();
  const std::size_t floor = map.size();
  map.push_back(low(V(0.51f, 0.52f, 0.015f), 1000));   // a floor voxel the tau missed
  map.push_back(low(V(0.51f, 0.52f, 0.065f), 1001));   // a foot 5.5 cm above the floor: next voxel up
  map.push_back(low(V(5.0f, 5.0f, 0.01f), 1002));      // nothing well-seen near it
  keep_supported(map, support_params());
  ASSERT_EQ(map.size(), floor + 1);
  EXPECT_EQ(map.back().first_seen, 1000u);  // order kept: the floor, then the supported voxel
  EXPECT_TRUE(map.back().low_count);
}

TEST(SurfaceSupport, ALineOrABlobIsNoPlane) {
  std::vector<MapPoint> map;
  std::uint64_t order = 0;
  for (int i = 0; i < 10; ++i) map.push_back(counted(V(0.025f + 0.05f * i, 0.025f, 0.025f), order++));  // an edge
  map.push_back(low(V(0.26f, 0.03f, 0.03f), order++));
  for (int i = 0; i < 3; ++i) {  // a 15 cm cube of voxels: a person's torso, well seen
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) map.push_back(counted(V(3.025f + 0.05f * i, 3.025f + 0.05f * j, 1.025f + 0.05f * k), order++));
    }
  }
  map.push_back(low(V(3.13f, 3.08f, 1.18f), order++));
  const std::size_t before = map.size();
  keep_supported(map, support_params());
  EXPECT_EQ(map.size(), before - 2);
  for (const MapPoint& m : map) EXPECT_FALSE(m.low_count);
}

TEST(SurfaceSupport, TooFewNeighboursAreNoSupport) {
  std::vector<MapPoint> map;
  for (int i = 0; i < 5; ++i) map.push_back(counted(V(0.025f + 0.05f * (i % 3), 0.025f + 0.05f * (i / 3), 0.01f), i));
  map.push_back(low(V(0.06f, 0.06f, 0.01f), 10));
  FusionParams p = support_params();
  p.support_min_voxels = 6;
  keep_supported(map, p);
  EXPECT_EQ(map.size(), 5u);
  p.support_min_voxels = 5;
  map.push_back(low(V(0.11f, 0.11f, 0.01f), 11));
  keep_supported(map, p);
  EXPECT_EQ(map.size(), 6u);
}

// A person walking by is locally as flat as a wall: a plane of well-seen voxels all hit within a
// few scans supports nothing; the same plane hit over 3 s does.
TEST(SurfaceSupport, AFlatPatchSeenForAMomentSupportsNothing) {
  for (std::uint32_t span : {3u, 30u}) {
    std::vector<MapPoint> map;
    for (int i = 0; i < 6; ++i) {
      for (int j = 0; j < 6; ++j) {
        const auto first = static_cast<std::uint32_t>(100 + (span * static_cast<std::uint32_t>(i)) / 6);
        MapPoint m = counted(V(2.01f, 1.025f + 0.05f * i, 1.025f + 0.05f * j), (std::uint64_t{first} << 32) | std::uint64_t(6 * i + j));
        m.last_scan = first + 2;
        map.push_back(m);
      }
    }
    MapPoint glimpse = low(V(2.012f, 1.16f, 1.16f), (std::uint64_t{101} << 32) | 99);
    glimpse.last_scan = 101;
    map.push_back(glimpse);
    FusionParams p = support_params();
    p.support_min_span_scans = 20;
    keep_supported(map, p);
    EXPECT_EQ(map.size(), span >= 20 ? 37u : 36u) << "hits over " << span << " scans";
  }
}

// Through MapFusion: a wall whose lower half is seen by every scan and whose upper band by one
// scan only. tau = 2 drops the band; with support it is kept; a blob seen once in mid-air is not.
TEST(SurfaceSupport, MapFusionKeepsTheGlimpsedBandOfAWall) {
  std::vector<V> often, once;
  for (int i = 0; i < 40; ++i) {
    for (int j = 0; j < 20; ++j) often.push_back(V(4.0f, 0.025f + 0.05f * i, 0.025f + 0.05f * j));
    once.push_back(V(4.0f, 0.025f + 0.05f * i, 1.025f));
  }
  for (int k = 0; k < 4; ++k) once.push_back(V(2.0f, 1.0f + 0.05f * k, 1.5f));  // in mid-air
  for (std::uint32_t radius : {0u, 2u}) {
    FusionParams p;
    p.free_space = false;
    p.support_radius_voxels = radius;
    MapFusion map(p);
    for (int s = 0; s < 25; ++s) map.add_scan(often);  // 2.5 s: more than support_min_span_scans
    map.add_scan(once);
    std::size_t low_count = 0;
    for (const MapPoint& m : map.output()) low_count += m.low_count;
    EXPECT_EQ(low_count, radius == 0 ? 0u : 40u) << "radius " << radius;
    EXPECT_EQ(map.keeps(V(4.0f, 0.5f, 1.03f)), radius > 0);
    EXPECT_FALSE(map.keeps(V(2.0f, 1.0f, 1.5f)));
  }
}

// A surface nothing saw three times: low-count voxels only, on one plane. A wall seen by scans
// spread over 10 s is glimpsed again and again; seen within a few tenths of a second it could be a
// person walking by, and stays out. A floor needs no span: people are upright.
TEST(SurfaceSupport, ALowCountPlaneSeenAgainAndAgainSupportsItself) {
  for (bool level : {false, true}) {
    for (std::uint32_t spread : {2u, 100u}) {
      std::vector<MapPoint> map;
      for (int i = 0; i < 10; ++i) {
        for (int j = 0; j < 10; ++j) {
          const auto scan = static_cast<std::uint32_t>(1 + (spread * static_cast<std::uint32_t>(i)) / 10);
          const float u = 0.025f + 0.05f * static_cast<float>(i), v = 0.025f + 0.05f * static_cast<float>(j);
          MapPoint m = low(level ? V(u, v, 0.01f) : V(3.01f, u, v), (std::uint64_t{scan} << 32) | std::uint64_t(10 * i + j));
          m.last_scan = scan;
          map.push_back(m);
        }
      }
      FusionParams p = support_params();
      p.support_min_span_scans = 10;
      keep_supported(map, p);
      EXPECT_EQ(map.size(), level || spread >= 10 ? 100u : 0u) << (level ? "floor" : "wall") << ", hits over " << spread << " scans";
    }
  }
}

// Nothing of a person is more than people's height above the floor they walk on: a wall's band
// glimpsed in a moment (a few scans) is kept 2.6 m above the floor under the walk, dropped 1.2 m
// above it (it could be a person walking by), and dropped without a walk or with the rule off.
TEST(SurfaceSupport, AGlimpsedPlaneAbovePeopleNeedsNoSpan) {
  std::vector<MapPoint> floor;
  std::uint64_t order = 0;
  for (int i = 0; i < 80; ++i) {  // a counted floor 4 m x 2 m at z = 0
    for (int j = 0; j < 40; ++j) floor.push_back(counted(V(0.025f + 0.05f * i, -0.975f + 0.05f * j, 0.0f), order++));
  }
  std::vector<Eigen::Vector3f> walk;
  for (int k = 0; k <= 30; ++k) walk.emplace_back(0.13f * static_cast<float>(k), 0.0f, 1.8f);
  const auto band = [&](float z) {  // 10 x 6 low-count voxels of a wall at x = 6, seen within 2 scans
    std::vector<MapPoint> map = floor;
    for (int i = 0; i < 10; ++i) {
      for (int j = 0; j < 6; ++j) {
        MapPoint m = low(V(6.01f, -0.225f + 0.05f * i, z + 0.025f + 0.05f * j), (std::uint64_t{200} << 32) | order++);
        m.last_scan = 201;
        map.push_back(m);
      }
    }
    return map;
  };
  FusionParams p = support_params();
  p.support_min_span_scans = 10;
  for (const float z : {2.6f, 1.2f}) {
    std::vector<MapPoint> map = band(z);
    const SupportReport r = keep_supported(map, p, walk);
    EXPECT_EQ(r.candidates, 60u);
    EXPECT_EQ(r.floor_stations, r.walk_stations);
    EXPECT_NEAR(r.sensor_height_m, 1.8, 0.001);
    EXPECT_EQ(r.kept, z > 2.2f ? 60u : 0u) << "band at " << z << " m";
    EXPECT_EQ(r.kept_above_people, r.kept);
    EXPECT_EQ(map.size(), floor.size() + r.kept);
  }
  std::vector<MapPoint> map = band(2.6f);
  EXPECT_EQ(keep_supported(map, p).kept, 0u);  // no walk: no floor to be above
  p.support_people_height_m = 0.0;
  map = band(2.6f);
  EXPECT_EQ(keep_supported(map, p, walk).kept, 0u);  // the rule off
}

TEST(SurfaceSupport, BadParametersNameTheField) {
  FusionParams p;
  p.support_radius_voxels = 9;
  EXPECT_THROW(validate(p), std::invalid_argument);
  p = FusionParams{};
  p.support_min_voxels = 2;
  EXPECT_THROW(validate(p), std::invalid_argument);
  p = FusionParams{};
  p.support_people_height_m = -1.0;
  EXPECT_THROW(validate(p), std::invalid_argument);
  p = FusionParams{};
  p.support_max_offset_m = 0.0;
  try {
    validate(p);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("support_max_offset_m"), std::string::npos);
  }
}

}  // namespace
}  // namespace armap::stable_map
