// The Kannala-Brandt fisheye model (kannala_brandt.hpp): projection against values worked by
// hand from the model's equations, unprojection as its inverse over the whole field of view
// (the rig's nominal lens: more than 90 deg off the axis), and the rays it refuses.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "armap/types/kannala_brandt.hpp"

namespace armap {
namespace {

// rig.md's nominal lens.
KannalaBrandt nominal() { return {930.0, 930.0, 1152.0, 1920.0, 0.02, -0.01, 0.003, -0.0005}; }

TEST(KannalaBrandt, ProjectsAsTheEquationsSay) {
  const FisheyeModel lens(nominal());
  const auto centre = lens.project(Eigen::Vector3d(0.0, 0.0, 2.0));
  ASSERT_TRUE(centre);
  EXPECT_NEAR(centre->x(), 1152.0, 1e-9);
  EXPECT_NEAR(centre->y(), 1920.0, 1e-9);
  // 45 deg to the right: theta = pi/4, theta_d = theta (1 + 0.02 t^2 - 0.01 t^4 + 0.003 t^6 - 0.0005 t^8).
  const double t = std::numbers::pi / 4.0, t2 = t * t;
  const double td = t * (1.0 + 0.02 * t2 - 0.01 * t2 * t2 + 0.003 * t2 * t2 * t2 - 0.0005 * t2 * t2 * t2 * t2);
  const auto right = lens.project(Eigen::Vector3d(1.0, 0.0, 1.0));
  ASSERT_TRUE(right);
  EXPECT_NEAR(right->x(), 1152.0 + 930.0 * td, 1e-9);
  EXPECT_NEAR(right->y(), 1920.0, 1e-9);
  // Behind the lens plane (100 deg off the axis, downwards) still lands in the image.
  const double a = 100.0 * std::numbers::pi / 180.0;
  const auto down = lens.project(Eigen::Vector3d(0.0, std::sin(a), std::cos(a)));
  ASSERT_TRUE(down);
  EXPECT_NEAR(down->y(), 1920.0 + 930.0 * kb_distort(nominal(), a), 1e-9);
}

TEST(KannalaBrandt, UnprojectInvertsProjectOverTheFieldOfView) {
  const FisheyeModel lens(nominal());
  EXPECT_GT(lens.max_theta(), 2.0);  // the nominal lens covers more than 115 deg off the axis
  for (double theta = 0.0; theta < lens.max_theta() - 1e-3; theta += 0.05) {
    for (double phi = -3.1; phi < 3.2; phi += 0.7) {
      const Eigen::Vector3d ray(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
      const auto px = lens.project(3.7 * ray);
      ASSERT_TRUE(px) << theta;
      const auto back = lens.unproject(*px);
      ASSERT_TRUE(back) << theta;
      EXPECT_LT((*back - ray).norm(), 1e-9) << "theta " << theta << " phi " << phi;
    }
  }
}

TEST(KannalaBrandt, RefusesWhatItCannotMap) {
  const FisheyeModel lens(nominal());
  EXPECT_FALSE(lens.project(Eigen::Vector3d(0.0, 0.0, 0.0)));
  EXPECT_FALSE(lens.project(Eigen::Vector3d(0.0, 0.0, -1.0)));  // straight behind
  EXPECT_FALSE(lens.project(Eigen::Vector3d(std::nan(""), 0.0, 1.0)));
  EXPECT_FALSE(lens.unproject(Eigen::Vector2d(1152.0 + 930.0 * 10.0, 1920.0)));  // beyond the field of view
  EXPECT_FALSE(FisheyeModel(KannalaBrandt{}).unproject(Eigen::Vector2d(1.0, 1.0)));  // no focal length
  const auto c = lens.unproject(Eigen::Vector2d(1152.0, 1920.0));
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->z(), 1.0, 1e-12);
  // A model whose theta_d turns back (k1 strongly negative) is used only up to the turn.
  const KannalaBrandt turning{500.0, 500.0, 0.0, 0.0, -0.3, 0.0, 0.0, 0.0};
  const FisheyeModel t(turning);
  EXPECT_NEAR(t.max_theta(), 1.0 / std::sqrt(0.9), 1e-6);  // d/dtheta (theta - 0.3 theta^3) = 0
  EXPECT_FALSE(t.project(Eigen::Vector3d(std::sin(1.2), 0.0, std::cos(1.2))));
}

}  // namespace
}  // namespace armap
