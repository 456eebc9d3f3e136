#include "armap/registration/local_geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <Eigen/Geometry>

namespace armap::registration {
namespace {

TEST(FitLine, RecoversTheDirectionOfCollinearPoints) {
  const Eigen::Vector3d dir = Eigen::Vector3d(1, 2, -0.5).normalized();
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 5; ++i) pts.push_back((Eigen::Vector3d(3, -1, 2) + 0.1 * i * dir).cast<float>());
  const auto line = fit_line(pts, 3.0);
  ASSERT_TRUE(line);
  EXPECT_NEAR(std::abs(line->direction.dot(dir)), 1.0, 1e-6);
  EXPECT_LT(((line->point - Eigen::Vector3d(3, -1, 2)).cross(dir)).norm(), 1e-5);
}

TEST(FitLine, RejectsAPatchOfAPlane) {
  const std::vector<Eigen::Vector3f> pts = {{0, 0, 0}, {0.1f, 0, 0}, {0, 0.1f, 0}, {0.1f, 0.1f, 0}, {0.05f, 0.05f, 0}};
  EXPECT_FALSE(fit_line(pts, 3.0));
}

TEST(FitPlane, RecoversTheNormalAndRejectsBentOrCollinearNeighbours) {
  std::vector<Eigen::Vector3f> pts = {{0, 0, 1}, {0.2f, 0, 1}, {0, 0.2f, 1}, {0.2f, 0.2f, 1}, {0.1f, 0.1f, 1}};
  const auto plane = fit_plane(pts, 0.05);
  ASSERT_TRUE(plane);
  EXPECT_NEAR(std::abs(plane->normal.z()), 1.0, 1e-9);
  EXPECT_NEAR(plane->point.z(), 1.0, 1e-6);
  pts[4].z() = 1.3f;  // one neighbour 30 cm off the plane (another surface): no plane
  EXPECT_FALSE(fit_plane(pts, 0.05));
  const std::vector<Eigen::Vector3f> collinear = {{0, 0, 0}, {0.1f, 0, 0}, {0.2f, 0, 0}, {0.3f, 0, 0}};
  EXPECT_FALSE(fit_plane(collinear, 0.05));
}

TEST(LocalGeometry, NonFiniteOrTooFewPointsGiveNoShape) {
  const std::vector<Eigen::Vector3f> nan_pts = {{0, 0, 0}, {std::nanf(""), 0, 0}, {0, 1, 0}, {1, 0, 0}};
  EXPECT_FALSE(fit_line(nan_pts, 3.0));
  EXPECT_FALSE(fit_plane(nan_pts, 0.05));
  const std::vector<Eigen::Vector3f> one = {{0, 0, 0}};
  EXPECT_FALSE(fit_line(one, 3.0));
  EXPECT_FALSE(fit_plane(one, 0.05));
  const std::vector<Eigen::Vector3f> same(5, Eigen::Vector3f(1, 1, 1));
  EXPECT_FALSE(fit_line(same, 3.0));
  EXPECT_FALSE(fit_plane(same, 0.05));
}

}  // namespace
}  // namespace armap::registration
