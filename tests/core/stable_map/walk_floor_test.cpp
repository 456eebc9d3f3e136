// The floor under the walk (walk_floor.hpp): found under every station of a walk over a floor,
// the sensor's height read back, a table beside the walk not taken for the floor, a stair's floor
// carried along, and nothing found where nothing was seen well; bad input gives no floor.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "armap/stable_map/walk_floor.hpp"

namespace armap::stable_map {
namespace {

using V = Eigen::Vector3f;

MapPoint seen(const V& p, bool low_count = false) { return MapPoint{p, 5, low_count ? 1u : 5u, V::Zero(), 0, low_count}; }

// A floor of 5 cm voxels over [x0, x1] x [-1, 1] at height z.
void add_floor(std::vector<MapPoint>& map, float x0, float x1, float z, bool low_count = false) {
  for (float x = x0 + 0.025f; x < x1; x += 0.05f) {
    for (float y = -0.975f; y < 1.0f; y += 0.05f) map.push_back(seen(V(x, y, z), low_count));
  }
}

std::vector<V> walk_along_x(float x0, float x1, float z, float step = 0.13f) {
  std::vector<V> walk;
  for (float x = x0; x <= x1; x += step) walk.emplace_back(x, 0.1f, z);
  return walk;
}

TEST(WalkFloor, FindsTheFloorUnderEveryStationAndTheSensorsHeight) {
  std::vector<MapPoint> map;
  add_floor(map, -1.0f, 11.0f, 0.012f);
  for (float x = 4.025f; x < 4.5f; x += 0.05f) {  // a table beside the walk, 0.75 m high
    for (float y = 0.3f; y < 0.8f; y += 0.05f) map.push_back(seen(V(x, y, 0.75f)));
  }
  const std::vector<V> walk = walk_along_x(0.0f, 10.0f, 1.812f);
  const WalkFloor floor(walk, map, 0.05);
  EXPECT_EQ(floor.stations(), 20u);  // every 0.5 m of the 10 m walk (0.13 m steps: 0.52 m apart)
  EXPECT_EQ(floor.stations_with_floor(), floor.stations());
  EXPECT_NEAR(floor.median_sensor_height_m(), 1.8, 0.002);
  ASSERT_TRUE(floor.height_above_floor(V(4.2f, 0.5f, 2.5f)));
  EXPECT_NEAR(*floor.height_above_floor(V(4.2f, 0.5f, 2.5f)), 2.488f, 0.002f);  // the floor, not the table
  EXPECT_NEAR(*floor.height_above_floor(V(30.0f, 5.0f, 3.0f)), 2.988f, 0.002f);  // far away: the nearest station
  // Beyond the maps' range (no cell to look up: UBSan checks the cast): still the nearest station.
  EXPECT_NEAR(*floor.height_above_floor(V(1e30f, 0.0f, 3.0f)), 2.988f, 0.002f);
}

TEST(WalkFloor, AStairsFloorIsCarriedAlong) {
  std::vector<MapPoint> map;
  add_floor(map, -1.0f, 5.0f, 0.0f);
  add_floor(map, 5.0f, 11.0f, 1.5f);  // the landing 1.5 m up
  const std::vector<V> lower = walk_along_x(0.0f, 4.5f, 1.8f), upper = walk_along_x(5.5f, 10.0f, 3.3f);
  std::vector<V> walk = lower;
  walk.insert(walk.end(), upper.begin(), upper.end());
  const WalkFloor floor(walk, map, 0.05);
  EXPECT_EQ(floor.stations_with_floor(), floor.stations());
  EXPECT_NEAR(*floor.height_above_floor(V(1.0f, 0.0f, 2.5f)), 2.5f, 0.002f);
  EXPECT_NEAR(*floor.height_above_floor(V(9.0f, 0.0f, 4.0f)), 2.5f, 0.002f);
  EXPECT_NEAR(floor.median_sensor_height_m(), 1.8, 0.002);
}

TEST(WalkFloor, NoWellSeenFloorNoHeight) {
  std::vector<MapPoint> map;
  add_floor(map, -1.0f, 11.0f, 0.0f, /*low_count=*/true);  // seen once everywhere
  const std::vector<V> walk = walk_along_x(0.0f, 10.0f, 1.8f);
  const WalkFloor floor(walk, map, 0.05);
  EXPECT_EQ(floor.stations_with_floor(), 0u);
  EXPECT_FALSE(floor.height_above_floor(V(1.0f, 0.0f, 2.5f)));
  EXPECT_EQ(floor.median_sensor_height_m(), 0.0);
  const float nan = std::nanf("");
  const std::vector<V> bad = {V(nan, 0.0f, 1.8f), V(0.0f, nan, 1.8f)};
  EXPECT_EQ(WalkFloor(bad, map, 0.05).stations(), 0u);  // non-finite positions are no stations
  const std::vector<V> huge = {V(1e30f, 0.0f, 1.8f), V(0.0f, -6000.0f, 1.8f)};
  EXPECT_EQ(WalkFloor(huge, map, 0.05).stations(), 0u);  // nor are those beyond the maps' range (UBSan)
  EXPECT_EQ(WalkFloor({}, map, 0.05).stations(), 0u);
  std::vector<MapPoint> good;
  add_floor(good, -1.0f, 11.0f, 0.0f);
  EXPECT_EQ(WalkFloor(walk, good, 0.0).stations_with_floor(), 0u);  // no bin size, no floor
  EXPECT_FALSE(WalkFloor(walk, good, 0.05).height_above_floor(V(nan, 0.0f, 1.0f)));
}

}  // namespace
}  // namespace armap::stable_map
