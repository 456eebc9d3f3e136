#include "armap/registration/feature_map.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "armap/registration/feature_matcher.hpp"
#include "synthetic_scene.hpp"

namespace armap::registration {
namespace {

using testing::FeatureScene;

std::vector<Eigen::Vector3f> within(const std::vector<Eigen::Vector3f>& pts, const Eigen::Vector3d& c, double r) {
  std::vector<Eigen::Vector3f> out;
  for (const auto& p : pts) {
    if ((p.cast<double>() - c).norm() <= r) out.push_back(p);
  }
  return out;
}

TEST(FeatureMap, KeepsTheTwoClassesApart) {
  FeatureMap map;
  EXPECT_TRUE(map.empty());
  const std::vector<Eigen::Vector3f> edges = {{0, 0, 0}, {0, 0, 0.5f}};
  const std::vector<Eigen::Vector3f> planars = {{5, 5, 0}};
  map.insert(FeatureKind::kEdge, edges);
  map.insert(FeatureKind::kPlanar, planars);
  EXPECT_EQ(map.count(FeatureKind::kEdge), 2u);
  EXPECT_EQ(map.count(FeatureKind::kPlanar), 1u);
  Eigen::Vector3f out[2];
  EXPECT_EQ(map.nearest(FeatureKind::kEdge, {5, 5, 0}, 2, 1.0f, out), 0);
  ASSERT_EQ(map.nearest(FeatureKind::kPlanar, {5, 5, 0.1f}, 2, 1.0f, out), 1);
  EXPECT_EQ(out[0], Eigen::Vector3f(5, 5, 0));
  map.clear();
  EXPECT_TRUE(map.empty());
}

// The memory requirement: once the operator has covered the area around him, the map must not
// grow with the length of the walk. A 700 m walk through a row of identical rooms, each step inserting
// what a 30 m sensor sees and cropping at the default 50 m radius: the peak footprint over the last
// 350 m may not exceed the peak over the first 350 m (past the first 100 m, when the 50 m radius is
// full) by more than 5 % (cells entering and leaving at the border differ by a fraction of a room).
TEST(FeatureMap, MemoryStaysBoundedOverALongWalk) {
  // 0.15 m grid: neither a multiple nor a divisor of the 0.2 m map spacing, so which grid points the
  // spacing test keeps does not hinge on float rounding of exactly 0.2 m distances.
  const FeatureScene building = testing::make_long_building(800.0, 0.15);
  FeatureMap map;
  std::size_t peak_bytes[2] = {0, 0}, peak_points[2] = {0, 0};
  for (int step = 0; step <= 700; step += 2) {
    const Eigen::Vector3d position(static_cast<double>(step) + 50.0, 0.0, 1.5);
    map.insert(FeatureKind::kEdge, within(building.edges_map, position, 30.0));
    map.insert(FeatureKind::kPlanar, within(building.planars_map, position, 30.0));
    map.crop(position);
    if (step < 100) continue;
    const int half = step < 400 ? 0 : 1;
    peak_bytes[half] = std::max(peak_bytes[half], map.memory_bytes());
    peak_points[half] = std::max(peak_points[half], map.count(FeatureKind::kPlanar) + map.count(FeatureKind::kEdge));
  }
  ASSERT_GT(peak_points[0], 10000u);
  EXPECT_LE(static_cast<double>(peak_points[1]), 1.05 * static_cast<double>(peak_points[0]));
  EXPECT_LE(static_cast<double>(peak_bytes[1]), 1.05 * static_cast<double>(peak_bytes[0]));
}

TEST(FeatureMap, CropKeepsOnlyTheRadius) {
  FeatureMapParams params;
  params.radius_m = 10.0;
  FeatureMap map(params);
  const FeatureScene building = testing::make_long_building(100.0, 0.2);
  map.insert(FeatureKind::kPlanar, building.planars_map);
  map.insert(FeatureKind::kEdge, building.edges_map);
  map.crop(Eigen::Vector3d(50, 0, 1));
  Eigen::Vector3f out[1];
  for (const auto& p : building.planars_map) {
    const double d = (p.cast<double>() - Eigen::Vector3d(50, 0, 1)).norm();
    // A cell is kept by its centre: points up to half a cell diagonal (0.87 m) beyond the radius may stay.
    if (d > 10.0 + 0.87) {
      EXPECT_EQ(map.nearest(FeatureKind::kPlanar, p, 1, 0.01f, out), 0);
    }
  }
  EXPECT_GT(map.count(FeatureKind::kPlanar), 0u);
}

TEST(FeatureMap, RejectsInvalidParameters) {
  FeatureMapParams p;
  p.radius_m = -1.0;
  EXPECT_THROW(FeatureMap{p}, std::invalid_argument);
  p = {};
  p.planar_voxel_m = 5.0;  // larger than a cell
  EXPECT_THROW(FeatureMap{p}, std::invalid_argument);
}

// The doorway case (office walk, issue 10): the map holds a 15 cm partition's corridor face only;
// a planar feature on its office face, seen from the office, is 15 cm from that plane. Matching it
// there pulls the pose 15 cm across the wall; with views it is no match.
TEST(FeatureMatcher, AThinWallsFarFaceIsNoMatchForTheNearOne) {
  FeatureMap map;
  std::vector<Eigen::Vector3f> corridor_face;
  for (float x = 0.05f; x < 4.0f; x += 0.2f) {
    for (float z = 0.05f; z < 2.5f; z += 0.2f) corridor_face.emplace_back(x, 0.0f, z);
  }
  map.insert(FeatureKind::kPlanar, corridor_face, Eigen::Vector3f(2.0f, -1.25f, 1.3f));
  FeatureMatcher matcher;
  const Eigen::Vector3f on_office_face(2.0f, 0.15f, 1.3f);
  const Eigen::Vector3f from_office = (Eigen::Vector3f(2.5f, 2.0f, 1.3f) - on_office_face).normalized();
  EXPECT_FALSE(matcher.match(map, FeatureKind::kPlanar, on_office_face, &from_office).has_value());
  // Without the view it matches the wrong face (what the odometry did before views).
  const auto blind = matcher.match(map, FeatureKind::kPlanar, on_office_face);
  ASSERT_TRUE(blind.has_value());
  EXPECT_NEAR(blind->point.y(), 0.0, 1e-6);
  // Seen from the corridor, a point 1 cm off the corridor face matches it.
  const Eigen::Vector3f near(2.0f, -0.01f, 1.3f);
  const Eigen::Vector3f from_corridor = (Eigen::Vector3f(1.0f, -1.25f, 1.3f) - near).normalized();
  ASSERT_TRUE(matcher.match(map, FeatureKind::kPlanar, near, &from_corridor).has_value());
}

}  // namespace
}  // namespace armap::registration
