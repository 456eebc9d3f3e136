#include "armap/registration/voxel_hash.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "armap/test/random_points.hpp"

namespace armap::registration {
namespace {

using test::random_points;

// Reference answer by brute force over what the hash actually stored.
std::vector<float> brute_force_d2(const std::vector<Eigen::Vector3f>& stored, const Eigen::Vector3f& q, int k,
                                  float max_dist) {
  std::vector<float> d2;
  for (const auto& p : stored) {
    const float d = (p - q).squaredNorm();
    if (d <= max_dist * max_dist) d2.push_back(d);
  }
  std::sort(d2.begin(), d2.end());
  if (d2.size() > static_cast<std::size_t>(k)) d2.resize(static_cast<std::size_t>(k));
  return d2;
}

TEST(VoxelHash, NearestAgreesWithBruteForceAcrossCellBorders) {
  VoxelHashParams params;
  params.min_point_spacing_m = 0.0;
  params.max_points_per_cell = 1000;
  VoxelHash hash(params);
  const auto pts = random_points(20000, 5.0f, 1);
  ASSERT_EQ(hash.insert(pts), pts.size());
  const auto queries = random_points(500, 5.5f, 2);
  std::vector<Eigen::Vector3f> out(8);
  for (float max_dist : {0.2f, 0.5f, 1.0f, 1.9f}) {
    for (const auto& q : queries) {
      const int n = hash.nearest(q, 8, max_dist, out.data());
      const auto expected = brute_force_d2(pts, q, 8, max_dist);
      ASSERT_EQ(static_cast<std::size_t>(n), expected.size());
      for (int i = 0; i < n; ++i)
        EXPECT_FLOAT_EQ((out[static_cast<std::size_t>(i)] - q).squaredNorm(), expected[static_cast<std::size_t>(i)]);
    }
  }
}

TEST(VoxelHash, SpacingKeepsOnePointPerNeighbourhoodSoReobservingDoesNotGrow) {
  VoxelHashParams params;
  params.min_point_spacing_m = 0.1;
  VoxelHash hash(params);
  std::vector<Eigen::Vector3f> line;
  for (int i = 0; i < 100; ++i) line.emplace_back(0.01f * static_cast<float>(i) + 0.005f, 0.5f, 0.5f);
  const std::size_t first = hash.insert(line);
  // 1 m of points 1 cm apart at 10 cm spacing: about one point per 10 cm.
  EXPECT_GE(first, 9u);
  EXPECT_LE(first, 11u);
  EXPECT_EQ(hash.insert(line), 0u);
  EXPECT_EQ(hash.point_count(), first);
}

TEST(VoxelHash, CapsPointsPerCell) {
  VoxelHashParams params;
  params.min_point_spacing_m = 0.0;
  params.max_points_per_cell = 7;
  VoxelHash hash(params);
  const std::vector<Eigen::Vector3f> same_cell(50, Eigen::Vector3f(0.5f, 0.5f, 0.5f));
  EXPECT_EQ(hash.insert(same_cell), 7u);
  EXPECT_EQ(hash.cell_count(), 1u);
}

TEST(VoxelHash, IgnoresNonFiniteAndHugePointsAndQueries) {
  VoxelHash hash;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<Eigen::Vector3f> bad = {{nan, 0, 0}, {0, inf, 0}, {0, 0, -inf}, {3e9f, 0, 0}, {1, 1, 1}};
  EXPECT_EQ(hash.insert(bad), 1u);
  Eigen::Vector3f out[5];
  EXPECT_EQ(hash.nearest({nan, 1, 1}, 5, 1.0f, out), 0);
  EXPECT_EQ(hash.nearest({1, 1, 1}, 5, nan, out), 0);
  EXPECT_EQ(hash.nearest({1, 1, 1}, 0, 1.0f, out), 0);
  EXPECT_EQ(hash.nearest({1, 1, 1}, -3, 1.0f, out), 0);
  // A hostile radius is clamped to two cells, so the query stays bounded and still finds the point.
  EXPECT_EQ(hash.nearest({1, 1, 1}, 5, 1e30f, out), 1);
  EXPECT_EQ(hash.nearest({1e8f, 1, 1}, 5, 1e30f, out), 0);
}

TEST(VoxelHash, CropDropsFarCellsAndKeepsNearOnes) {
  VoxelHashParams params;
  params.min_point_spacing_m = 0.0;
  VoxelHash hash(params);
  const std::vector<Eigen::Vector3f> pts = {{0.5f, 0.5f, 0.5f}, {10.5f, 0.5f, 0.5f}, {-30.5f, 0.5f, 0.5f}};
  hash.insert(pts);
  hash.crop(Eigen::Vector3d::Zero(), 11.0);
  EXPECT_EQ(hash.point_count(), 2u);
  EXPECT_EQ(hash.cell_count(), 2u);
  // A cropped cell's storage is reused by the next new cell: the footprint does not grow.
  const std::size_t after_crop = hash.memory_bytes();
  const std::vector<Eigen::Vector3f> elsewhere = {{5.5f, 5.5f, 0.5f}};
  hash.insert(elsewhere);
  EXPECT_EQ(hash.memory_bytes(), after_crop);
  EXPECT_EQ(hash.cell_count(), 3u);
  hash.crop(Eigen::Vector3d(100, 0, 0), 1.0);
  EXPECT_TRUE(hash.empty());
  EXPECT_EQ(hash.cell_count(), 0u);
  EXPECT_THROW(hash.crop(Eigen::Vector3d(std::nan(""), 0, 0), 1.0), std::invalid_argument);
}

// Cropping deletes from the open-addressing table by backward shift; after many insert/crop rounds
// every surviving point must still be found (a broken probe chain would hide some).
TEST(VoxelHash, InsertAndCropRoundsKeepEveryLivePointFindable) {
  VoxelHashParams params;
  params.min_point_spacing_m = 0.0;
  params.max_points_per_cell = 1000;
  VoxelHash hash(params);
  std::vector<Eigen::Vector3f> live;
  auto cell_centre = [](const Eigen::Vector3f& p) {  // 1 m cells
    return Eigen::Vector3d(static_cast<double>(std::floor(p.x()) + 0.5f), static_cast<double>(std::floor(p.y()) + 0.5f),
                           static_cast<double>(std::floor(p.z()) + 0.5f));
  };
  for (int round = 0; round < 40; ++round) {
    const Eigen::Vector3d centre(2.0 * round, 0.0, 0.0);
    auto pts = random_points(500, 6.0f, 100u + static_cast<std::uint32_t>(round));
    for (auto& p : pts) p += centre.cast<float>();
    hash.insert(pts);
    live.insert(live.end(), pts.begin(), pts.end());
    hash.crop(centre, 8.0);
    std::erase_if(live, [&](const Eigen::Vector3f& p) { return (cell_centre(p) - centre).norm() > 8.0; });
  }
  ASSERT_EQ(live.size(), hash.point_count());
  Eigen::Vector3f out[1];
  for (const auto& p : live) {
    ASSERT_EQ(hash.nearest(p, 1, 0.001f, out), 1);
    EXPECT_EQ(out[0], p);
  }
}

TEST(VoxelHash, RejectsInvalidParameters) {
  VoxelHashParams p;
  p.cell_size_m = 0.0;
  EXPECT_THROW(VoxelHash{p}, std::invalid_argument);
  p = {};
  p.min_point_spacing_m = 2.0;
  EXPECT_THROW(VoxelHash{p}, std::invalid_argument);
  p = {};
  p.max_points_per_cell = 0;
  EXPECT_THROW(VoxelHash{p}, std::invalid_argument);
  p.max_points_per_cell = 5000;
  EXPECT_THROW(VoxelHash{p}, std::invalid_argument);
}

// The two faces of a 15 cm partition, sampled every 0.25 m (just over the planar map's 0.2 m
// spacing), each with the direction it was seen from: from the corridor (y < 0) and from the office
// (y > 0.15).
struct ThinWall {
  std::vector<Eigen::Vector3f> near_face, far_face, near_views, far_views;
  ThinWall() {
    for (int i = 0; i < 16; ++i) {
      for (int j = 0; j < 10; ++j) {
        const float x = 0.1f + 0.25f * static_cast<float>(i), z = 0.1f + 0.25f * static_cast<float>(j);
        near_face.emplace_back(x, 0.0f, z);
        near_views.emplace_back(0.0f, -1.0f, 0.0f);
        far_face.emplace_back(x, 0.15f, z);
        far_views.emplace_back(0.0f, 1.0f, 0.0f);
      }
    }
  }
};

TEST(VoxelHash, BothFacesOfAThinWallGetInWhenTheirViewsAreKnown) {
  VoxelHashParams params;
  params.min_point_spacing_m = 0.2;
  params.max_points_per_cell = 100;
  const ThinWall wall;
  VoxelHash blind(params);
  blind.insert(wall.near_face);
  // Without views the far face is crowded out by the near one: the map cannot hold the wall.
  EXPECT_EQ(blind.insert(wall.far_face), 0u);
  VoxelHash seeing(params);
  EXPECT_EQ(seeing.insert(wall.near_face, wall.near_views), wall.near_face.size());
  EXPECT_EQ(seeing.insert(wall.far_face, wall.far_views), wall.far_face.size());
  // Re-observing a face from its own side still does not grow the map.
  EXPECT_EQ(seeing.insert(wall.far_face, wall.far_views), 0u);
}

TEST(VoxelHash, AQueryWithAViewMeetsOnlyPointsSeenFromItsSide) {
  VoxelHashParams params;
  params.min_point_spacing_m = 0.2;
  params.max_points_per_cell = 100;
  const ThinWall wall;
  VoxelHash hash(params);
  hash.insert(wall.near_face, wall.near_views);
  hash.insert(wall.far_face, wall.far_views);
  const Eigen::Vector3f q(2.0f, 0.16f, 1.2f);
  std::vector<Eigen::Vector3f> out(8), views(8);
  const Eigen::Vector3f from_office(0.0f, 1.0f, 0.0f);
  ASSERT_EQ(hash.nearest(q, 8, 1.0f, out.data(), &from_office, views.data()), 8);
  for (int i = 0; i < 8; ++i) {
    EXPECT_NEAR(out[static_cast<std::size_t>(i)].y(), 0.15f, 1e-6f);
    EXPECT_EQ(views[static_cast<std::size_t>(i)], from_office);
  }
  // Without a view both faces answer: the 8 nearest straddle the wall.
  ASSERT_EQ(hash.nearest(q, 8, 1.0f, out.data()), 8);
  EXPECT_TRUE(std::any_of(out.begin(), out.end(), [](const Eigen::Vector3f& p) { return p.y() < 0.01f; }));
  // A point stored without a view (zero) meets every query.
  VoxelHash unknown(params);
  unknown.insert(wall.near_face);
  EXPECT_EQ(unknown.nearest(q, 8, 1.0f, out.data(), &from_office), 8);
}

TEST(VoxelHash, ViewsMustMatchThePoints) {
  VoxelHash hash;
  const std::vector<Eigen::Vector3f> points = {{0, 0, 0}, {1, 0, 0}};
  const std::vector<Eigen::Vector3f> views = {{0, 0, 1}};
  EXPECT_THROW(hash.insert(points, views), std::invalid_argument);
}

}  // namespace
}  // namespace armap::registration
