// The IMU's mount against the trajectory (core/global_opt imu_mount): a walk of turns, gait bounce
// and sway, its IMU synthesised from the true base frame (bias, MTi-3 class noise), and its
// trajectory given in a base frame that is off the IMU's by a known C, with pose noise: the estimate
// finds C where the motion excites it and stays at the prior where it does not.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "armap/global_opt/imu_mount.hpp"

using namespace armap;
using armap::global_opt::estimate_imu_mount;
using armap::global_opt::ImuMountParams;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
const Eigen::Vector3d kGravity(0, 0, -9.80665);
constexpr TstUs kT0 = 1'778'578'000'000'000;

// The IMU's (true base) pose at t: turning walks with the gait's bounce and sway, or a straight
// walk that never rotates (a trolley: nothing makes the lever arm observable).
Pose3d true_base(double t, bool turning) {
  const double yaw = turning ? 0.8 * t + 0.6 * std::sin(0.5 * t) : 0.3;
  const double sway = turning ? 1.0 : 0.0;
  const double roll = sway * 0.02 * std::sin(2 * kPi * 0.9 * t), pitch = sway * 0.03 * std::sin(2 * kPi * 1.8 * t + 0.5);
  const double bounce = 0.03 * std::sin(2 * kPi * 1.8 * t);
  const Eigen::Vector3d p = turning ? Eigen::Vector3d(3 * std::cos(0.3 * t), 3 * std::sin(0.3 * t), 1.2 + bounce)
                                    : Eigen::Vector3d(1.1 * t, 0.4 * t, 1.2 + bounce);
  return Pose3d::from_xyz_rpy(p, roll, pitch, yaw);
}

struct Walk {
  std::vector<TstUs> stamps;
  std::vector<Pose3d> T_map_base;  // in the frame the trajectory calls base: B' = B * C^-1
  std::vector<ImuSample> imu;
};

Walk make_walk(const Pose3d& C, double duration_s, bool turning, std::uint32_t seed, double imu_gap_from_s = -1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  auto noise = [&](double sigma) { return Eigen::Vector3d(sigma * n(rng), sigma * n(rng), sigma * n(rng)); };
  Walk w;
  const Pose3d C_inv = C.inverse();
  for (double t = 0; t <= duration_s; t += 0.1) {
    w.stamps.push_back(kT0 + static_cast<TstUs>(std::llround(t * 1e6)));
    const Pose3d noisy(Eigen::Quaterniond(so3_exp(noise(0.01 * kDeg))), noise(0.001));
    w.T_map_base.push_back(true_base(t, turning) * C_inv * noisy);
  }
  const Eigen::Vector3d b_g(0.002, -0.001, 0.003), b_a(0.03, -0.02, 0.04);
  constexpr double h = 1e-4;
  for (double t = -0.05; t <= duration_s + 0.05; t += 0.01) {
    if (imu_gap_from_s >= 0 && t > imu_gap_from_s && t < imu_gap_from_s + 1.0) continue;  // the IMU silent 1 s
    const Pose3d T = true_base(t, turning);
    const Eigen::Matrix3d R = T.rotation_matrix();
    const Eigen::Matrix3d dR = (true_base(t + h, turning).rotation_matrix() - true_base(t - h, turning).rotation_matrix()) / (2 * h);
    const Eigen::Matrix3d W = R.transpose() * dR;
    const Eigen::Vector3d omega(W(2, 1), W(0, 2), W(1, 0));
    const Eigen::Vector3d acc = (true_base(t + h, turning).translation() - 2 * T.translation() +
                                 true_base(t - h, turning).translation()) / (h * h);
    ImuSample s;
    s.tst_us = kT0 + static_cast<TstUs>(std::llround(t * 1e6));
    s.gyro_rad_s = omega + b_g + noise(1.2e-3);
    s.accel_m_s2 = R.transpose() * (acc - kGravity) + b_a + noise(0.012);
    w.imu.push_back(s);
  }
  return w;
}

const Pose3d kC = Pose3d::from_xyz_rpy({0.008, -0.005, 0.006}, 0.1 * kDeg, -0.15 * kDeg, 0.2 * kDeg);

}  // namespace

TEST(ImuMount, TurningWalkFindsTheLeverArmAndTheTilt) {
  const Walk w = make_walk(kC, 120.0, true, 1);
  std::string why;
  const auto m = estimate_imu_mount(w.stamps, w.T_map_base, w.imu, ImuMountParams{}, &why);
  ASSERT_TRUE(m) << why;
  const Eigen::Vector3d dt = m->correction.translation() - kC.translation();
  const Eigen::Vector3d dr = so3_log(kC.rotation().conjugate() * m->correction.rotation());
  // Yaw turns observe the horizontal lever arm and the rotation's roll and pitch.
  EXPECT_LT(std::abs(dt.x()), 1.5e-3) << dt.transpose();
  EXPECT_LT(std::abs(dt.y()), 1.5e-3) << dt.transpose();
  EXPECT_LT(std::abs(dr.x()), 0.02 * kDeg) << dr.transpose() / kDeg;
  EXPECT_LT(std::abs(dr.y()), 0.02 * kDeg) << dr.transpose() / kDeg;
  // Every error within 4 sigma of what the estimate says of itself, and the sigma not vacuous.
  for (int k = 0; k < 3; ++k) {
    EXPECT_LT(std::abs(dt(k)), 4 * m->sigma_translation_m(k) + 2e-4) << "axis " << k;
    EXPECT_LT(std::abs(dr(k)), 4 * m->sigma_rotation_rad(k) + 0.005 * kDeg) << "axis " << k;
  }
  EXPECT_LT(m->sigma_translation_m.head<2>().maxCoeff(), 3e-3);
  EXPECT_TRUE(m->translation_observed[0] && m->translation_observed[1]);
  EXPECT_TRUE(m->rotation_observed[0] && m->rotation_observed[1]);
  EXPECT_NEAR(m->gyro_bias.x(), 0.002, 2e-4);
  EXPECT_NEAR(m->gyro_bias.z(), 0.003, 2e-4);
  EXPECT_NEAR(m->accel_bias_start.x(), 0.03, 0.01);
  EXPECT_NEAR(m->gravity_map.z(), -9.80665, 0.01);
  EXPECT_GT(m->translation_windows, 1000u);
}

TEST(ImuMount, WalkWithoutRotationLeavesTheLeverArmAtThePrior) {
  // No rotation at all: the lever arm is not observable and the estimate must not invent one.
  const Walk w = make_walk(kC, 60.0, false, 2);
  ImuMountParams params;
  const auto m = estimate_imu_mount(w.stamps, w.T_map_base, w.imu, params);
  ASSERT_TRUE(m);
  // (the truth is 11 mm away; pose noise alone moves it by ~1-2 mm)
  EXPECT_LT(m->correction.translation().norm(), 3e-3) << m->correction.translation().transpose();
  EXPECT_GE(m->sigma_translation_m.minCoeff(), params.prior_translation_sigma_m);  // and it says so
  EXPECT_FALSE(m->translation_observed[0] || m->translation_observed[1] || m->translation_observed[2]);
}

TEST(ImuMount, AnImuGapSkipsTheWindowsAcrossIt) {
  const Walk whole = make_walk(kC, 60.0, true, 3);
  const Walk gap = make_walk(kC, 60.0, true, 3, 30.0);
  const auto a = estimate_imu_mount(whole.stamps, whole.T_map_base, whole.imu, ImuMountParams{});
  const auto b = estimate_imu_mount(gap.stamps, gap.T_map_base, gap.imu, ImuMountParams{});
  ASSERT_TRUE(a && b);
  EXPECT_LT(b->translation_windows + 10, a->translation_windows);
  EXPECT_LT((b->correction.translation() - kC.translation()).head<2>().norm(), 2e-3);
}

TEST(ImuMount, NoEstimateWithoutEnoughInput) {
  const Walk w = make_walk(kC, 20.0, true, 4);
  std::string why;
  EXPECT_FALSE(estimate_imu_mount(w.stamps, w.T_map_base, {}, ImuMountParams{}, &why));
  EXPECT_EQ(why, "no IMU samples");
  std::vector<Pose3d> short_poses(w.T_map_base.begin(), w.T_map_base.end() - 1);
  EXPECT_FALSE(estimate_imu_mount(w.stamps, short_poses, w.imu, ImuMountParams{}, &why));
  EXPECT_EQ(why, "stamps and poses differ in number");
  std::vector<TstUs> backwards = w.stamps;
  std::swap(backwards[3], backwards[4]);
  EXPECT_FALSE(estimate_imu_mount(backwards, w.T_map_base, w.imu, ImuMountParams{}, &why));
  EXPECT_EQ(why, "stamps not strictly increasing");
  // The IMU over the first 2 s only: too few windows, said with the count.
  std::vector<ImuSample> early(w.imu.begin(), w.imu.begin() + 200);
  EXPECT_FALSE(estimate_imu_mount(w.stamps, w.T_map_base, early, ImuMountParams{}, &why));
  EXPECT_NE(why.find("rotation windows with the IMU throughout"), std::string::npos) << why;
  // Hostile samples are skipped, not used.
  Walk bad = w;
  bad.imu[100].accel_m_s2.x() = std::nan("");
  bad.imu[200].tst_us = bad.imu[150].tst_us;  // out of order
  EXPECT_TRUE(estimate_imu_mount(bad.stamps, bad.T_map_base, bad.imu, ImuMountParams{}, &why)) << why;
}
