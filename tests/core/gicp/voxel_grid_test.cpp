#include "armap/gicp/voxel_grid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>
#include <vector>

namespace armap::gicp {
namespace {

TEST(VoxelGrid, KeepsTheCentroidOfEachVoxelInVoxelOrder) {
  const std::vector<Eigen::Vector3f> pts = {{0.01f, 0.01f, 0.01f}, {0.09f, 0.05f, 0.03f}, {-0.05f, 0.0f, 0.0f},
                                            {0.15f, 0.0f, 0.0f},   {0.05f, 0.03f, 0.05f}};
  const auto out = voxel_downsample(pts, 0.1);
  ASSERT_EQ(out.size(), 3u);
  // Voxel order: x index -1, 0, 1.
  EXPECT_TRUE(out[0].isApprox(Eigen::Vector3f(-0.05f, 0.0f, 0.0f)));
  EXPECT_TRUE(out[1].isApprox(Eigen::Vector3f(0.05f, 0.03f, 0.03f)));
  EXPECT_TRUE(out[2].isApprox(Eigen::Vector3f(0.15f, 0.0f, 0.0f)));
}

TEST(VoxelGrid, TheInputOrderDoesNotChangeTheVoxels) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-3.0f, 3.0f);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 50000; ++i) pts.emplace_back(u(rng), u(rng), 0.1f * u(rng));
  const auto a = voxel_downsample(pts, 0.2);
  std::reverse(pts.begin(), pts.end());
  const auto b = voxel_downsample(pts, 0.2);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_LT((a[i] - b[i]).norm(), 1e-5f);
  // Every centroid lies in its own voxel, no two in the same one.
  for (std::size_t i = 1; i < a.size(); ++i) EXPECT_NE(a[i], a[i - 1]);
}

TEST(VoxelGrid, BadPointsAreIgnoredAndLeaveTheResultBitIdentical) {
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 1000; ++i) pts.emplace_back(0.013f * static_cast<float>(i), 0.5f, 0.007f * static_cast<float>(i % 17));
  const auto clean = voxel_downsample(pts, 0.1);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  pts.insert(pts.begin() + 10, Eigen::Vector3f(nan, 0.0f, 0.0f));
  pts.insert(pts.begin() + 500, Eigen::Vector3f(0.0f, -inf, 0.0f));
  pts.emplace_back(0.0f, 0.0f, 5.0e6f);
  const auto dirty = voxel_downsample(pts, 0.1);
  ASSERT_EQ(clean.size(), dirty.size());
  for (std::size_t i = 0; i < clean.size(); ++i) EXPECT_EQ(clean[i], dirty[i]);
  EXPECT_TRUE(voxel_downsample(std::vector<Eigen::Vector3f>{}, 0.1).empty());
  EXPECT_TRUE(voxel_downsample(std::vector<Eigen::Vector3f>{{nan, nan, nan}}, 0.1).empty());
}

TEST(VoxelGrid, FarCoordinatesAndTinyVoxelsStayInRange) {
  const std::vector<Eigen::Vector3f> pts = {{-9.99e5f, 9.99e5f, 0.0f}, {9.99e5f, -9.99e5f, 1.0f}};
  EXPECT_EQ(voxel_downsample(pts, 0.001).size(), 2u);
}

TEST(VoxelGrid, InvalidSizesThrow) {
  const std::vector<Eigen::Vector3f> pts = {{0.0f, 0.0f, 0.0f}};
  for (const double s : {0.0, -0.1, 1e-4, 101.0, std::numeric_limits<double>::quiet_NaN(),
                         std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW(voxel_downsample(pts, s), std::invalid_argument) << s;
  }
}

}  // namespace
}  // namespace armap::gicp
