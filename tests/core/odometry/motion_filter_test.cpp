#include "armap/odometry/motion_filter.hpp"

#include <cmath>
#include <numbers>

#include <Eigen/Cholesky>

#include <gtest/gtest.h>

#include "armap/types/pose.hpp"

namespace armap::odometry {
namespace {

constexpr double kGravity = 9.80665;
constexpr TstUs kStart = 5'000'000;

// A level rig accelerating along its own x: the accelerometer reads the push plus gravity's reaction.
ImuSample level_sample(TstUs t_us, double accel_x, const Eigen::Vector3d& gyro = Eigen::Vector3d::Zero()) {
  ImuSample s;
  s.tst_us = t_us;
  s.gyro_rad_s = gyro;
  s.accel_m_s2 = Eigen::Vector3d(accel_x, 0.0, kGravity);
  return s;
}

Matrix6d pose_information(double rotation_sigma_rad, double translation_sigma_m) {
  Matrix6d info = Matrix6d::Zero();
  info.diagonal().head<3>().setConstant(1.0 / (rotation_sigma_rad * rotation_sigma_rad));
  info.diagonal().tail<3>().setConstant(1.0 / (translation_sigma_m * translation_sigma_m));
  return info;
}

TEST(MotionFilter, IntegratesConstantAccelerationToTheExactPositionAndVelocity) {
  ImuBuffer imu;
  const double a = 0.8;  // m/s^2
  for (int i = 0; i <= 60; ++i) ASSERT_TRUE(imu.add(level_sample(kStart + i * 10'000, a)));
  MotionFilter filter;
  filter.initialise(Pose3d(), kStart);
  // Off the sample instants on purpose: the pieces between stamps are integrated at their middle.
  ASSERT_TRUE(filter.predict(&imu, kStart + 503'700));
  const double t = 0.5037;
  EXPECT_NEAR(filter.pose().translation().x(), 0.5 * a * t * t, 1e-9);
  EXPECT_NEAR(filter.velocity_map().x(), a * t, 1e-9);
  EXPECT_NEAR(filter.pose().translation().z(), 0.0, 1e-9);  // gravity cancelled exactly
  EXPECT_LT(filter.pose().translation().tail<2>().norm(), 1e-9);
}

TEST(MotionFilter, TurnsWithTheGyroAndPushesAlongTheTurnedAxis) {
  ImuBuffer imu;
  const double w = 0.5;  // rad/s about z, no push: the position must stay put while the yaw grows
  for (int i = 0; i <= 40; ++i) imu.add(level_sample(kStart + i * 10'000, 0.0, Eigen::Vector3d(0, 0, w)));
  MotionFilter filter;
  filter.initialise(Pose3d(), kStart);
  ASSERT_TRUE(filter.predict(&imu, kStart + 400'000));
  EXPECT_NEAR(so3_log(filter.pose().rotation()).z(), w * 0.4, 1e-9);
  EXPECT_LT(filter.pose().translation().norm(), 1e-9);
  EXPECT_NEAR(filter.rate_base().z(), w, 1e-12);
}

TEST(MotionFilter, WithoutImuKeepsTheBodyFrameVelocityThroughATurn) {
  MotionFilter filter;
  filter.initialise(Pose3d(), kStart);
  filter.set_velocity(Eigen::Vector3d(1.0, 0.0, 0.0), 0.1);
  filter.set_rate_base(Eigen::Vector3d(0, 0, std::numbers::pi / 2));  // a quarter turn a second
  EXPECT_FALSE(filter.predict(nullptr, kStart + 1'000'000));
  // The walker turned 90 deg and kept walking forward: velocity now along map y.
  EXPECT_NEAR(filter.velocity_map().x(), 0.0, 1e-9);
  EXPECT_NEAR(filter.velocity_map().y(), 1.0, 1e-9);
  EXPECT_NEAR(filter.velocity_base().x(), 1.0, 1e-9);
  // Position: the trapezoid of the two velocities (a chord of the arc), not the stale one.
  EXPECT_NEAR(filter.pose().translation().x(), 0.5, 1e-9);
  EXPECT_NEAR(filter.pose().translation().y(), 0.5, 1e-9);
}

TEST(MotionFilter, PositionFixesObserveAVelocityTheFilterDidNotKnow) {
  // The rig glides at 1.2 m/s with the IMU reading nothing but gravity (the filter starts believing
  // it is at rest); registrations at 10 Hz must teach it the velocity through the correlations.
  const double v = 1.2;
  ImuBuffer imu(10'000'000);
  for (int i = 0; i <= 320; ++i) imu.add(level_sample(kStart + i * 10'000, 0.0));
  MotionFilter filter;
  filter.initialise(Pose3d(), kStart);
  for (int k = 1; k <= 30; ++k) {
    const TstUs t = kStart + k * 100'000;
    ASSERT_TRUE(filter.predict(&imu, t));
    const Pose3d truth(Eigen::Quaterniond::Identity(), Eigen::Vector3d(v * tst_to_seconds(t - kStart), 0, 0));
    filter.update(truth, pose_information(1e-3, 5e-3));
  }
  EXPECT_NEAR(filter.velocity_map().x(), v, 0.03);
  EXPECT_LT(filter.velocity_map().tail<2>().norm(), 1e-6);
  // The prediction is now the motion: the next prior lands within a few mm of the truth.
  ASSERT_TRUE(filter.predict(&imu, kStart + 3'100'000));
  EXPECT_NEAR(filter.pose().translation().x(), v * 3.1, 0.005);
}

TEST(MotionFilter, AnUnobservedDirectionKeepsItsUncertainty) {
  // A corridor's axis (x): the registration says nothing there (zero information), so x stays as
  // uncertain as predicted (it shrinks only by its small correlation with the observed pitch, through
  // gravity), while the observed y becomes as certain as the scan.
  ImuBuffer imu;
  for (int i = 0; i <= 20; ++i) imu.add(level_sample(kStart + i * 10'000, 0.5));
  MotionFilter filter;
  filter.initialise(Pose3d(), kStart);
  ASSERT_TRUE(filter.predict(&imu, kStart + 200'000));
  const double predicted_x = filter.pose().translation().x();
  const double var_x_before = filter.pose_covariance()(3, 3);
  Matrix6d info = pose_information(1e-3, 5e-3);
  info.row(3).setZero();
  info.col(3).setZero();
  const Pose3d measured(Eigen::Quaterniond::Identity(), Eigen::Vector3d(predicted_x, 0.002, -0.001));
  filter.update(measured, info);
  EXPECT_DOUBLE_EQ(filter.pose().translation().x(), predicted_x);
  EXPECT_GT(filter.pose_covariance()(3, 3), 0.99 * var_x_before);
  EXPECT_LE(filter.pose_covariance()(3, 3), var_x_before);
  EXPECT_LT(filter.pose_covariance()(4, 4), 5e-3 * 5e-3);  // y learnt from the scan
  // Covariance stays symmetric and positive definite.
  const Matrix15d& P = filter.covariance();
  EXPECT_LT((P - P.transpose()).norm(), 1e-15);
  EXPECT_EQ(Eigen::LLT<Matrix15d>(P).info(), Eigen::Success);
}

TEST(MotionFilter, APredictionToThePastIsANoOp) {
  ImuBuffer imu;
  for (int i = 0; i <= 20; ++i) imu.add(level_sample(kStart + i * 10'000, 1.0));
  MotionFilter filter;
  filter.initialise(Pose3d(), kStart + 100'000);
  const Matrix15d before = filter.covariance();
  filter.predict(&imu, kStart + 50'000);
  EXPECT_EQ(filter.tst_us(), kStart + 100'000);
  EXPECT_EQ(filter.covariance(), before);
  EXPECT_LT(filter.pose().translation().norm(), 1e-15);
}

}  // namespace
}  // namespace armap::odometry
