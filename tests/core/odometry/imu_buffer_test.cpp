#include "armap/odometry/imu_buffer.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "armap/types/pose.hpp"

namespace armap::odometry {
namespace {

ImuSample sample_at(TstUs t_us, const Eigen::Vector3d& gyro) {
  ImuSample s;
  s.tst_us = t_us;
  s.gyro_rad_s = gyro;
  s.accel_m_s2 = Eigen::Vector3d(0, 0, 9.80665);
  return s;
}

TEST(ImuBuffer, ConstantRateIntegratesToTheExactRotation) {
  ImuBuffer imu;
  const Eigen::Vector3d w(0.3, -0.2, 1.1);
  const Eigen::Vector3d bias(0.01, 0.02, -0.03);
  for (int i = 0; i <= 100; ++i) ASSERT_TRUE(imu.add(sample_at(1'000'000 + i * 10'000, w + bias)));
  // Between sample instants and off them: the rotation is exp(w * dt) for any bracket.
  const TstUs from = 1'003'700, to = 1'517'300;
  const Eigen::Quaterniond q = imu.rotation_between(from, to, bias);
  const Eigen::Quaterniond expected = so3_exp(w * (tst_to_seconds(to - from)));
  EXPECT_LT(rotation_angle_between(q, expected), 1e-9);
  // Backwards is the inverse.
  EXPECT_LT(rotation_angle_between(imu.rotation_between(to, from, bias), expected.conjugate()), 1e-9);
  EXPECT_TRUE(imu.mean_rate(from, to, bias).isApprox(w, 1e-9));
}

TEST(ImuBuffer, LinearlyChangingRateIsIntegratedPiecewise) {
  // Rate about z growing linearly: angle = integral of a*t = a*T^2/2, exact for the trapezoid rule.
  ImuBuffer imu;
  const double a = 2.0;  // rad/s^2
  for (int i = 0; i <= 50; ++i) imu.add(sample_at(i * 10'000, Eigen::Vector3d(0, 0, a * i * 0.01)));
  const double angle = so3_log(imu.rotation_between(0, 500'000, Eigen::Vector3d::Zero())).z();
  EXPECT_NEAR(angle, a * 0.5 * 0.5 / 2.0, 1e-9);
}

TEST(ImuBuffer, CoverageNeedsBracketingSamplesWithoutGaps) {
  ImuBuffer imu(2'000'000, 35'000);
  for (int i = 0; i < 10; ++i) imu.add(sample_at(i * 10'000, Eigen::Vector3d::Zero()));
  for (int i = 15; i < 30; ++i) imu.add(sample_at(i * 10'000, Eigen::Vector3d::Zero()));  // 60 ms hole
  EXPECT_TRUE(imu.covers(0, 90'000));
  EXPECT_TRUE(imu.covers(150'000, 290'000));
  EXPECT_FALSE(imu.covers(50'000, 200'000));   // across the hole
  EXPECT_FALSE(imu.covers(150'000, 300'001));  // past the newest sample
  EXPECT_EQ(imu.counters().gaps, 1u);
}

TEST(ImuBuffer, RefusesNonFiniteAndOutOfOrderSamples) {
  ImuBuffer imu;
  EXPECT_TRUE(imu.add(sample_at(100, Eigen::Vector3d::Zero())));
  EXPECT_FALSE(imu.add(sample_at(100, Eigen::Vector3d::Zero())));
  EXPECT_FALSE(imu.add(sample_at(50, Eigen::Vector3d::Zero())));
  EXPECT_FALSE(imu.add(sample_at(200, Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0, 0))));
  EXPECT_EQ(imu.counters().accepted, 1u);
  EXPECT_EQ(imu.counters().out_of_order, 2u);
  EXPECT_EQ(imu.counters().non_finite, 1u);
}

TEST(ImuBuffer, PruneKeepsTheWindowBounded) {
  ImuBuffer imu(200'000);
  for (int i = 0; i < 100'000; ++i) {
    imu.add(sample_at(i * 10'000, Eigen::Vector3d::Zero()));
    imu.prune(i * 10'000);
  }
  EXPECT_LE(imu.samples().size(), 22u);
}

}  // namespace
}  // namespace armap::odometry
