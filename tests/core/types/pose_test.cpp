#include "armap/types/pose.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

namespace armap {
namespace {

Pose3d random_pose(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Quaterniond q(u(rng), u(rng), u(rng), u(rng));
  return {q.normalized(), Eigen::Vector3d(u(rng), u(rng), u(rng)) * 10.0};
}

TEST(Pose, CompositionIsAssociativeAndInverseCancels) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 200; ++i) {
    const Pose3d a = random_pose(rng), b = random_pose(rng), c = random_pose(rng);
    const Eigen::Vector3d p(1.5, -2.0, 0.25);
    EXPECT_LT((((a * b) * c) * p - (a * (b * c)) * p).norm(), 1e-9);
    EXPECT_LT(((a * a.inverse()) * p - p).norm(), 1e-9);
    EXPECT_LT((a.matrix() * b.matrix() - (a * b).matrix()).norm(), 1e-9);
  }
}

TEST(Pose, RpyFollowsRosConvention) {
  // Pitch +25 deg turns the sensor's x axis down toward -z (rig.md).
  const Pose3d t = Pose3d::from_xyz_rpy({0, 0, 0}, 0.0, 25.0 * std::numbers::pi / 180.0, 0.0);
  const Eigen::Vector3d x = t.rotation() * Eigen::Vector3d::UnitX();
  EXPECT_LT(x.z(), -0.4);
  EXPECT_NEAR(x.z(), -std::sin(25.0 * std::numbers::pi / 180.0), 1e-12);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ang(-3.0, 3.0), half(-1.5, 1.5);
  for (int i = 0; i < 200; ++i) {
    const double r = ang(rng), p = half(rng), y = ang(rng);
    const Eigen::Vector3d rpy = Pose3d::from_xyz_rpy({0, 0, 0}, r, p, y).rpy();
    EXPECT_NEAR(rpy.x(), r, 1e-9);
    EXPECT_NEAR(rpy.y(), p, 1e-9);
    EXPECT_NEAR(rpy.z(), y, 1e-9);
  }
}

TEST(Pose, ExpLogRoundTripIncludingTinyAngles) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double scale : {1e-14, 1e-8, 1e-3, 1.0, 3.0}) {
    for (int i = 0; i < 50; ++i) {
      Eigen::Vector3d w(u(rng), u(rng), u(rng));
      w = w.normalized() * scale * std::abs(u(rng));
      EXPECT_LT((so3_log(so3_exp(w)) - w).norm(), 1e-12 + 1e-12 * scale);
    }
  }
}

TEST(Pose, FiniteOnlyWhenEveryCoefficientIs) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(pose_finite(Pose3d::from_xyz_rpy({1e6, -2, 3}, 0.1, 0.2, 0.3)));
  EXPECT_FALSE(pose_finite(Pose3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, nan, 0))));
  EXPECT_FALSE(pose_finite(Pose3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(inf, 0, 0))));
  EXPECT_FALSE(pose_finite(Pose3d(Eigen::Quaterniond(inf, 0, 0, 0), Eigen::Vector3d::Zero())));
}

TEST(Pose, InterpolationEndpointsAndMidpoint) {
  const Pose3d a = Pose3d::from_xyz_rpy({0, 0, 0}, 0, 0, 0);
  const Pose3d b = Pose3d::from_xyz_rpy({2, 0, 0}, 0, 0, std::numbers::pi / 2);
  const Pose3d m = interpolate(a, b, 0.5);
  EXPECT_NEAR(m.translation().x(), 1.0, 1e-12);
  EXPECT_NEAR(m.rpy().z(), std::numbers::pi / 4, 1e-12);
  EXPECT_NEAR(rotation_angle_between(interpolate(a, b, 1.0).rotation(), b.rotation()), 0.0, 1e-9);
}

}  // namespace
}  // namespace armap
