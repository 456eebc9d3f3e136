#include "armap/gicp/covariance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "armap/gicp/prepared_cloud.hpp"

namespace armap::gicp {
namespace {

// A 4 x 4 m patch of the plane through `origin` with unit normal `n`, sampled every 0.1 m, with
// optional noise along the normal.
std::vector<Eigen::Vector3f> plane(const Eigen::Vector3d& origin, const Eigen::Vector3d& n, double noise_m,
                                   std::uint32_t seed) {
  const Eigen::Vector3d u = n.unitOrthogonal(), v = n.cross(u);
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Eigen::Vector3f> pts;
  for (int i = -20; i <= 20; ++i)
    for (int j = -20; j <= 20; ++j) {
      pts.push_back((origin + 0.1 * i * u + 0.1 * j * v + noise_m * g(rng) * n).cast<float>());
    }
  return pts;
}

TEST(Covariance, PointsOnAPlaneGetItsNormalAndEigenvaluesEpsOneOne) {
  // Tilted and 300 m from the origin, where a one-pass sum of squares in float would lose it.
  const Eigen::Vector3d n = Eigen::Vector3d(0.3, -0.4, 0.8).normalized();
  const auto pts = plane({300.0, -120.0, 15.0}, n, 0.0, 1);
  const KdTree tree(pts);
  CovarianceParams params;
  std::vector<Eigen::Vector3f> normals;
  std::vector<std::uint8_t> valid;
  estimate_normals(tree, pts, params, normals, valid);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    ASSERT_TRUE(valid[i]);
    EXPECT_GT(std::abs(normals[i].cast<double>().dot(n)), 1.0 - 1e-6) << i;
  }
  const Eigen::Matrix3d C = plane_covariance(normals[0].cast<double>(), params.plane_epsilon);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C);
  // To the rounding of a float unit normal (|n|^2 = 1 +- 1e-7).
  EXPECT_NEAR(eig.eigenvalues()(0), 1e-3, 1e-6);
  EXPECT_NEAR(eig.eigenvalues()(1), 1.0, 1e-6);
  EXPECT_NEAR(eig.eigenvalues()(2), 1.0, 1e-6);
  EXPECT_GT(std::abs(eig.eigenvectors().col(0).dot(n)), 1.0 - 1e-6);
}

TEST(Covariance, NoisyPlaneNormalsStayWithinAFewDegrees) {
  const Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  const auto pts = plane(Eigen::Vector3d::Zero(), n, 0.01, 2);
  const KdTree tree(pts);
  std::vector<Eigen::Vector3f> normals;
  std::vector<std::uint8_t> valid;
  estimate_normals(tree, pts, CovarianceParams{}, normals, valid);
  double worst = 0.0;
  for (std::size_t i = 0; i < pts.size(); ++i) worst = std::max(worst, std::acos(std::abs(normals[i].cast<double>().dot(n))));
  // 20 neighbours over ~0.25 m with 1 cm noise: measured 3.7 degrees at worst.
  EXPECT_LT(worst * 180.0 / std::numbers::pi, 6.0);
}

TEST(Covariance, IsolatedPointsGetNoNormalAndPreprocessDropsThem) {
  auto pts = plane(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 0.0, 3);
  const std::size_t on_plane = pts.size();
  pts.emplace_back(10.0f, 10.0f, 10.0f);
  pts.emplace_back(-10.0f, 10.0f, 10.0f);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  pts.emplace_back(nan, 0.0f, 0.0f);
  PreprocessParams params;
  params.voxel_size_m = 0.0;
  const PreparedCloud cloud = preprocess(pts, params);
  EXPECT_EQ(cloud.counts.input, on_plane + 3);
  EXPECT_EQ(cloud.counts.usable, on_plane + 2);
  EXPECT_EQ(cloud.counts.without_normal, 2u);
  EXPECT_EQ(cloud.size(), on_plane);
  EXPECT_EQ(cloud.tree.size(), on_plane);
  EXPECT_EQ(cloud.normals.size(), on_plane);
}

TEST(Covariance, InvalidParametersThrow) {
  const std::vector<Eigen::Vector3f> pts(10, Eigen::Vector3f::Zero());
  const auto bad = [&](auto&& edit) {
    PreprocessParams p;
    edit(p);
    EXPECT_THROW(preprocess(pts, p), std::invalid_argument);
  };
  bad([](PreprocessParams& p) { p.covariance.neighbours = 2; });
  bad([](PreprocessParams& p) { p.covariance.neighbours = 65; });
  bad([](PreprocessParams& p) { p.covariance.max_neighbour_distance_m = 0.0; });
  bad([](PreprocessParams& p) { p.covariance.max_neighbour_distance_m = std::numeric_limits<double>::infinity(); });
  bad([](PreprocessParams& p) { p.covariance.plane_epsilon = 0.0; });
  bad([](PreprocessParams& p) { p.covariance.plane_epsilon = 1.5; });
  bad([](PreprocessParams& p) { p.voxel_size_m = -1.0; });
  bad([](PreprocessParams& p) { p.voxel_size_m = std::numeric_limits<double>::quiet_NaN(); });
  bad([](PreprocessParams& p) { p.leaf_size = 0; });
}

}  // namespace
}  // namespace armap::gicp
