#include "armap/odometry/sweep_motion.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace armap::odometry {
namespace {

// A sweep seen by a lidar mounted at T_base_lidar while base moves with T_ref_base(t) =
// (exp(w dt), v dt): each point of a fixed set of world points (in base at the reference time) is
// measured at its own time. De-skew must give the points back.
struct MovingSweep {
  Eigen::Vector3d w{0.2, -0.1, 0.9};   // rad/s
  Eigen::Vector3d v{1.4, 0.2, -0.05};  // m/s
  Pose3d T_base_lidar = Pose3d::from_xyz_rpy({0.12, 0.0, 0.2}, 0.0, 0.4363, 0.0);
  TstUs stamp_us = 5'000'000'000;
  TstUs reference_us = stamp_us + 50'000;
  std::vector<Eigen::Vector3d> world_ref;
  std::vector<LidarPoint> points;

  MovingSweep() {
    for (int i = 0; i < 2000; ++i) {
      const double a = 2 * std::numbers::pi * i / 2000.0;
      const Eigen::Vector3d p_ref(8 * std::cos(a), 5 * std::sin(a), 0.3 * std::sin(7 * a));
      const std::int32_t dt_ns = i * 50'000;  // 100 ms rotation
      const double t_rel_s = (static_cast<double>(stamp_us - reference_us) * 1e3 + dt_ns) * 1e-9;
      const Pose3d T_ref_base(so3_exp(w * t_rel_s), v * t_rel_s);
      const Eigen::Vector3d p_lidar = T_base_lidar.inverse() * (T_ref_base.inverse() * p_ref);
      LidarPoint lp;
      lp.x = static_cast<float>(p_lidar.x());
      lp.y = static_cast<float>(p_lidar.y());
      lp.z = static_cast<float>(p_lidar.z());
      lp.dt_ns = dt_ns;
      world_ref.push_back(p_ref);
      points.push_back(lp);
    }
  }
};

double max_error(const MovingSweep& s, const std::vector<Eigen::Vector3f>& out) {
  double worst = 0;
  for (std::size_t i = 0; i < out.size(); ++i) worst = std::max(worst, (out[i].cast<double>() - s.world_ref[i]).norm());
  return worst;
}

TEST(SweepMotion, ConstantMotionDeskewRecoversThePoints) {
  MovingSweep s;
  const auto m = SweepMotion::constant(s.w, s.stamp_us, s.stamp_us + 100'000, s.reference_us, s.v);
  std::vector<Eigen::Vector3f> out;
  m.deskew(s.points, s.stamp_us, s.T_base_lidar, out);
  ASSERT_EQ(out.size(), s.points.size());
  // float storage of points 8 m away: ~1 µm; table interpolation: < 1e-6 rad.
  EXPECT_LT(max_error(s, out), 2e-5);
}

TEST(SweepMotion, GyroDeskewMatchesTheConstantRateModel) {
  MovingSweep s;
  ImuBuffer imu;
  for (TstUs t = s.stamp_us - 30'000; t <= s.stamp_us + 130'000; t += 10'000) {
    ImuSample sample;
    sample.tst_us = t;
    sample.gyro_rad_s = s.w + Eigen::Vector3d(0.01, 0, 0);  // a known bias, removed below
    imu.add(sample);
  }
  const auto m =
      SweepMotion::from_imu(imu, Eigen::Vector3d(0.01, 0, 0), s.stamp_us, s.stamp_us + 100'000, s.reference_us, s.v);
  std::vector<Eigen::Vector3f> out;
  m.deskew(s.points, s.stamp_us, s.T_base_lidar, out);
  EXPECT_LT(max_error(s, out), 2e-5);
}

TEST(SweepMotion, WithoutDeskewTheSkewIsCentimetres) {
  // The test above would pass with any motion if the geometry hid it: show that skipping the
  // motion leaves errors of the size walking and turning make (v * 50 ms, w * 50 ms * 8 m).
  MovingSweep s;
  const auto still = SweepMotion::constant(Eigen::Vector3d::Zero(), s.stamp_us, s.stamp_us + 100'000, s.reference_us,
                                           Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3f> out;
  still.deskew(s.points, s.stamp_us, s.T_base_lidar, out);
  EXPECT_GT(max_error(s, out), 0.2);
}

TEST(SweepMotion, DeskewPointsKeepsFieldsAndRestampsToTheReference) {
  MovingSweep s;
  s.points[3].ring = 7;
  s.points[3].intensity = 42;
  s.points[5].x = std::numeric_limits<float>::quiet_NaN();
  const auto m = SweepMotion::constant(s.w, s.stamp_us, s.stamp_us + 100'000, s.reference_us, s.v);
  std::vector<LidarPoint> out;
  m.deskew_points(s.points, s.stamp_us, s.T_base_lidar, out);
  ASSERT_EQ(out.size(), s.points.size() - 1);  // the NaN point is dropped
  EXPECT_EQ(out[3].ring, 7);
  EXPECT_EQ(out[3].intensity, 42);
  EXPECT_EQ(out[0].dt_ns, -50'000'000);
  EXPECT_NEAR(out[0].x, s.world_ref[0].x(), 2e-5);
}

}  // namespace
}  // namespace armap::odometry
