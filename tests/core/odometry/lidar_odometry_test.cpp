// The odometry on a scene simple enough to ray-cast in the test: a 16-beam lidar (RS-16 angles and
// timing) in a box room with a pillar, moving at 1 m/s while turning at 0.5 rad/s, with an ideal
// IMU. Shows, without the simulator: the poses follow the motion, de-skew is what makes them
// accurate, the front end waits for the IMU and runs without it once it stops (flagged), and the
// gyro bias is learnt while standing still.
#include "armap/odometry/odometry_front_end.hpp"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <thread>

#include <gtest/gtest.h>

#include "armap/config/rig_config.hpp"

namespace armap::odometry {
namespace {

constexpr double kGravity = 9.80665;

struct Box {
  Eigen::Vector3d lo, hi;
};

// Distance along the unit ray (o, d) to the room's walls from inside, or to the pillar if nearer.
double cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const Box room{{-6, -4, -1.5}, {8, 4, 1.6}};
  const Box pillars[] = {{{2.0, 1.0, -1.5}, {2.4, 1.4, 1.6}},
                         {{-2.5, -2.2, -1.5}, {-2.2, -1.9, 1.6}},
                         {{4.0, -3.0, -1.5}, {5.0, -2.5, 0.2}}};
  double t_exit = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 1e-12) t_exit = std::min(t_exit, (room.hi[a] - o[a]) / d[a]);
    if (d[a] < -1e-12) t_exit = std::min(t_exit, (room.lo[a] - o[a]) / d[a]);
  }
  for (const Box& b : pillars) {
    double t0 = 0, t1 = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      if (std::abs(d[a]) < 1e-12) {
        if (o[a] < b.lo[a] || o[a] > b.hi[a]) t0 = t1 + 1;
        continue;
      }
      double ta = (b.lo[a] - o[a]) / d[a], tb = (b.hi[a] - o[a]) / d[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    if (t0 <= t1 && t0 > 0) t_exit = std::min(t_exit, t0);
  }
  return t_exit;
}

// The operator's motion: standing until start_s, then speeding up smoothly over ramp_s (a walk
// starts within about a second; an instant step of 1 m/s is not a motion a body makes) to a steady
// walk along x while turning at a steady rate.
struct Motion {
  double speed = 1.0;     // m/s, along world x
  double yaw_rate = 0.5;  // rad/s
  double start_s = 0.0;
  double ramp_s = 1.0;
  // Fraction of the steady rate reached at t (raised cosine) and its integral (seconds at full rate).
  double ramp(double t_s) const {
    const double s = t_s - start_s;
    if (s <= 0) return 0;
    return s >= ramp_s ? 1.0 : 0.5 * (1.0 - std::cos(std::numbers::pi * s / ramp_s));
  }
  double ramp_integral(double t_s) const {
    const double s = std::clamp(t_s - start_s, 0.0, ramp_s);
    const double in_ramp = 0.5 * (s - ramp_s / std::numbers::pi * std::sin(std::numbers::pi * s / ramp_s));
    return in_ramp + std::max(0.0, t_s - start_s - ramp_s);
  }
  // d(ramp)/dt: the walk's acceleration along x is speed * ramp_rate.
  double ramp_rate(double t_s) const {
    const double s = t_s - start_s;
    if (s <= 0 || s >= ramp_s) return 0;
    return 0.5 * std::numbers::pi / ramp_s * std::sin(std::numbers::pi * s / ramp_s);
  }
  Pose3d at(double t_s) const {
    const double s = ramp_integral(t_s);
    return Pose3d(so3_exp(Eigen::Vector3d(0, 0, yaw_rate * s)), Eigen::Vector3d(-3 + speed * s, 0, 0));
  }
};

constexpr TstUs kT0 = 1'700'000'000'000'000;

// One 0.1 s rotation of a lidar at the base origin starting at t_s (1800 azimuth columns, RS-16
// elevations, columns 55.5 us apart).
Scan rotation(const Motion& m, double t_s, const Pose3d& T_base_lidar = Pose3d::identity(), std::uint8_t lidar_id = 0) {
  Scan scan;
  scan.lidar_id = lidar_id;
  scan.stamp_tst_us = kT0 + static_cast<TstUs>(std::llround(t_s * 1e6));
  scan.complete = true;
  scan.packets = 75;
  const double kElevDeg[16] = {-15, -13, -11, -9, -7, -5, -3, -1, 15, 13, 11, 9, 7, 5, 3, 1};
  for (int col = 0; col < 1800; ++col) {
    const std::int32_t dt_ns = col * 55'555;
    const Pose3d T = m.at(t_s + dt_ns * 1e-9) * T_base_lidar;
    const double az = col * 0.2 * std::numbers::pi / 180.0;
    for (int laser = 0; laser < 16; ++laser) {
      const double el = kElevDeg[laser] * std::numbers::pi / 180.0;
      const Eigen::Vector3d d_lidar(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      const double range = cast(T.translation(), T.rotation() * d_lidar);
      if (!std::isfinite(range) || range > 100) continue;
      const Eigen::Vector3d p = d_lidar * range;
      LidarPoint lp;
      lp.x = static_cast<float>(p.x());
      lp.y = static_cast<float>(p.y());
      lp.z = static_cast<float>(p.z());
      lp.dt_ns = dt_ns;
      lp.ring = static_cast<std::uint16_t>(laser < 8 ? laser : 23 - laser);
      lp.lidar_id = lidar_id;
      scan.points.push_back(lp);
    }
  }
  return scan;
}

ImuSample imu_at(const Motion& m, double t_s, const Eigen::Vector3d& bias = Eigen::Vector3d::Zero()) {
  ImuSample s;
  s.tst_us = kT0 + static_cast<TstUs>(std::llround(t_s * 1e6));
  s.gyro_rad_s = Eigen::Vector3d(0, 0, m.yaw_rate * m.ramp(t_s)) + bias;
  // Specific force: the walk's acceleration along world x (the ramp) minus gravity, in base.
  s.accel_m_s2 = m.at(t_s).rotation().conjugate() * Eigen::Vector3d(m.speed * m.ramp_rate(t_s), 0, kGravity);
  return s;
}

config::RigConfig one_lidar_rig() {
  const char* src = std::getenv("ARMAP_SOURCE_DIR");
  config::RigConfig rig =
      config::load_rig_config(std::string(src != nullptr ? src : ".") + "/firmware_config/rig.yaml");
  rig.lidars.resize(1);
  rig.lidars[0].T_base_lidar = Pose3d::identity();
  return rig;
}

struct OdomRun {
  std::vector<OdometryResult> results;
  double max_translation_error_m = 0;
  double max_rotation_error_rad = 0;
};

// Feeds `seconds` of rotations and IMU samples (until imu_until_s) in arrival order: a rotation
// arrives when it ends, an IMU sample 6 ms after it was taken.
OdomRun run(const Motion& m, double seconds, const OdometryParams& params, double imu_until_s = 1e9,
            const Eigen::Vector3d& gyro_bias = Eigen::Vector3d::Zero()) {
  OdometryFrontEnd front(one_lidar_rig(), params);
  OdomRun r;
  OdometryResult out;
  int next_imu = 0;
  for (int k = 0; k * 0.1 < seconds; ++k) {
    const double t_end = (k + 1) * 0.1;
    for (; next_imu * 0.01 + 0.006 <= t_end; ++next_imu) {
      if (next_imu * 0.01 < imu_until_s) front.add_imu(imu_at(m, next_imu * 0.01, gyro_bias));
    }
    front.add_scan(rotation(m, k * 0.1));
    while (front.poll(out)) r.results.push_back(out);
  }
  front.finish();
  while (front.poll(out)) r.results.push_back(out);
  // Compare motion relative to the first pose (the map frame starts there).
  if (r.results.empty()) return r;
  const auto truth = [&](TstUs t) { return m.at(tst_to_seconds(t - kT0)); };
  const Pose3d est0 = r.results.front().T_map_base, true0 = truth(r.results.front().stamp_tst_us);
  for (const auto& res : r.results) {
    const Pose3d e = est0.inverse() * res.T_map_base, g = true0.inverse() * truth(res.stamp_tst_us);
    r.max_translation_error_m = std::max(r.max_translation_error_m, (e.translation() - g.translation()).norm());
    r.max_rotation_error_rad = std::max(r.max_rotation_error_rad, rotation_angle_between(e.rotation(), g.rotation()));
  }
  return r;
}

TEST(LidarOdometry, FollowsAWalkingAndTurningLidarWithinTheBudget) {
  const OdomRun r = run(Motion{}, 2.0, {});
  ASSERT_GE(r.results.size(), 18u);
  for (const auto& res : r.results) {
    EXPECT_NE(res.health, Health::kLost) << describe_flags(res.flags);
    EXPECT_TRUE(res.T_map_base.translation().allFinite());
  }
  // 1.5 m and 43 deg of motion with noise-free returns. The bound is two thirds of the issue's
  // 3 cm ATE budget at every single pose, and a tenth of the turn's per-rotation skew (2.9 deg).
  // Measured: 9.6 mm, 0.10 deg; what remains is the sparse 16-beam map (0.2 m planar spacing), not
  // the motion model: with rotation only the error is 0.9 mm.
  EXPECT_LT(r.max_translation_error_m, 0.02);
  EXPECT_LT(r.max_rotation_error_rad, 0.29 * std::numbers::pi / 180.0);
  std::printf("deskewed: max error %.2f mm, %.3f deg\n", r.max_translation_error_m * 1e3,
              r.max_rotation_error_rad * 180.0 / std::numbers::pi);
}

TEST(LidarOdometry, WithoutDeskewTheSameWalkTurnsWorse) {
  OdometryParams params;
  params.deskew = false;
  const OdomRun skewed = run(Motion{}, 2.0, params);
  const OdomRun deskewed = run(Motion{}, 2.0, {});
  // The skew of one rotation is 0.1 m of travel and 2.9 deg of turn; the estimate absorbs part of
  // it, but the turn shows (measured 0.22 against 0.10 deg).
  EXPECT_GT(skewed.max_rotation_error_rad, 1.5 * deskewed.max_rotation_error_rad);
  std::printf("no de-skew: max error %.2f mm, %.3f deg\n", skewed.max_translation_error_m * 1e3,
              skewed.max_rotation_error_rad * 180.0 / std::numbers::pi);
}

TEST(LidarOdometry, RunsOnWithoutTheImuAndSaysSo) {
  OdometryParams params;
  const OdomRun r = run(Motion{}, 2.0, params, /*imu_until_s=*/0.8);
  int without = 0;
  for (const auto& res : r.results) {
    const bool no_imu = (res.flags & kFlagNoImu) != 0;
    const double t = tst_to_seconds(res.stamp_tst_us - kT0);
    if (t > 0.95) {
      EXPECT_TRUE(no_imu) << t;  // after the stream ends (plus the sweep's own span)
    }
    if (no_imu) {
      EXPECT_EQ(res.health, Health::kDegraded);
    }
    EXPECT_NE(res.health, Health::kLost);
    without += no_imu;
  }
  EXPECT_GE(without, 10);
  // The last rate is a good prior for a steady turn: within the same bound as with the IMU.
  EXPECT_LT(r.max_translation_error_m, 0.02);
}

TEST(LidarOdometry, LearnsTheGyroBiasWhileStandingStill) {
  Motion m;
  m.start_s = 3.0;                                   // three seconds standing, then walking
  const Eigen::Vector3d bias(0.003, -0.002, 0.004);  // rad/s: MTi-3 turn-on bias class
  const OdomRun r = run(m, 4.0, {}, 1e9, bias);
  ASSERT_FALSE(r.results.empty());
  const auto& last = r.results.back();
  EXPECT_LT((last.gyro_bias_rad_s - bias).norm(), 2e-4) << last.gyro_bias_rad_s.transpose();
  int still = 0;
  for (const auto& res : r.results) still += (res.flags & kFlagStandingStill) != 0;
  EXPECT_GE(still, 10);
}

// Two lidars as on the rig (horizontal, and tilted 25 deg), the tilted one mounted 8 mm / 0.3 deg
// off its nominal pose (the size of a real backpack's error); the walk starts after half a second,
// too short a stand for any stand-time calibration.
struct CalibrationWalk {
  Pose3d mount_error = Pose3d::from_xyz_rpy({0.005, -0.004, 0.004}, 0.003, -0.003, 0.0035);
  Pose3d true_mount;
  std::vector<OdometryResult> results;
  MountCalibrationResult calibration;
  Pose3d calibrated_mount;
};

CalibrationWalk walk_with_a_mount_error(MountSolveRunner* runner) {
  config::RigConfig rig = one_lidar_rig();
  rig.lidars.resize(2);
  rig.lidars[1] = rig.lidars[0];
  rig.lidars[1].id = "lidar_t";
  rig.lidars[1].T_base_lidar = Pose3d::from_xyz_rpy({0.12, 0.0, -0.15}, 0.0, 25.0 * std::numbers::pi / 180.0, 0.0);
  CalibrationWalk walk;
  walk.true_mount = walk.mount_error * rig.lidars[1].T_base_lidar;
  Motion m;
  m.start_s = 0.5;
  OdometryParams params;
  // The room is 14 m long: an 8 s walk, so every second sweep is kept and a solve is tried every 2 s.
  params.mount_calibration.keep_every_sweeps = 2;
  params.mount_calibration.attempt_every_s = 2.0;
  params.mount_calibration.give_up_s = 7.5;
  OdometryFrontEnd front(rig, params);
  front.odometry().set_mount_solve_runner(runner);
  OdometryResult out;
  int next_imu = 0;
  for (int k = 0; k < 80; ++k) {
    for (; next_imu * 0.01 + 0.006 <= (k + 1) * 0.1; ++next_imu) front.add_imu(imu_at(m, next_imu * 0.01));
    front.add_scan(rotation(m, k * 0.1));
    front.add_scan(rotation(m, k * 0.1 + 0.037, walk.true_mount, 1));
    while (front.poll(out)) walk.results.push_back(out);
  }
  walk.calibration = front.odometry().mount_calibration();
  walk.calibrated_mount = front.odometry().rig().lidars[1].T_base_lidar;
  return walk;
}

TEST(LidarOdometry, CalibratesTheTiltedLidarsMountWhileWalking) {
  const CalibrationWalk walk = walk_with_a_mount_error(nullptr);
  const auto& calibration = walk.calibration;
  ASSERT_EQ(calibration.state, MountCalibrationState::kCalibrated);
  const Pose3d residual = walk.calibrated_mount * walk.true_mount.inverse();
  // The tilted lidar is matched against the lead lidar's map built at the lead lidar's poses, so
  // what remains is of the order of the lead lidar's own pose error in this room (up to 5 mm,
  // LidarOdometry.FollowsAWalkingAndTurningLidarWithinTheBudget), worst along z, which only the
  // far floor observes here (measured 7.55 mm / 0.315 deg -> 2.2 mm / 0.005 deg). At least half of
  // the translation error and nine tenths of the rotation error must go.
  const Pose3d& mount_error = walk.mount_error;
  EXPECT_LT(residual.translation().norm(), 0.5 * mount_error.translation().norm())
      << residual.translation().transpose();
  EXPECT_LT(so3_log(residual.rotation()).norm(), 0.1 * so3_log(mount_error.rotation()).norm());
  EXPECT_EQ(calibration.unobserved_directions, 0);
  std::printf("mount error %.2f mm / %.3f deg, calibrated after %.1f s: %.2f mm / %.4f deg\n",
              mount_error.translation().norm() * 1e3, so3_log(mount_error.rotation()).norm() * 180 / std::numbers::pi,
              calibration.elapsed_s, residual.translation().norm() * 1e3,
              so3_log(residual.rotation()).norm() * 180 / std::numbers::pi);
}

// Solves on a thread of its own, late on purpose (as a loaded machine would be): the daemon's way.
class SlowThreadRunner final : public MountSolveRunner {
 public:
  void start(MountSolveJob& job) override {
    ++started;
    worker_ = std::thread([&job] {
      std::this_thread::sleep_for(std::chrono::milliseconds(150));
      solve(job);
    });
  }
  void wait() override {
    if (worker_.joinable()) worker_.join();
  }
  ~SlowThreadRunner() override { wait(); }
  int started = 0;

 private:
  std::thread worker_;
};

TEST(LidarOdometry, AMountSolveOnAnotherThreadGivesTheSamePosesAsInline) {
  SlowThreadRunner runner;
  const CalibrationWalk threaded = walk_with_a_mount_error(&runner);
  const CalibrationWalk inline_walk = walk_with_a_mount_error(nullptr);
  EXPECT_GE(runner.started, 2);
  ASSERT_EQ(threaded.calibration.state, MountCalibrationState::kCalibrated);
  EXPECT_EQ(threaded.calibration.attempts, inline_walk.calibration.attempts);
  EXPECT_EQ(threaded.calibration.elapsed_s, inline_walk.calibration.elapsed_s);
  EXPECT_EQ(threaded.calibrated_mount.translation(), inline_walk.calibrated_mount.translation());
  ASSERT_EQ(threaded.results.size(), inline_walk.results.size());
  for (std::size_t i = 0; i < threaded.results.size(); ++i) {
    EXPECT_EQ(threaded.results[i].T_map_base.translation(), inline_walk.results[i].T_map_base.translation()) << i;
    EXPECT_EQ(threaded.results[i].flags, inline_walk.results[i].flags) << i;
  }
}

TEST(LidarOdometry, SameInputSameOutput) {
  const OdomRun a = run(Motion{}, 1.0, {});
  const OdomRun b = run(Motion{}, 1.0, {});
  ASSERT_EQ(a.results.size(), b.results.size());
  for (std::size_t i = 0; i < a.results.size(); ++i) {
    EXPECT_EQ(a.results[i].T_map_base.translation(), b.results[i].T_map_base.translation());
    EXPECT_EQ(a.results[i].T_map_base.rotation().coeffs(), b.results[i].T_map_base.rotation().coeffs());
  }
}

}  // namespace
}  // namespace armap::odometry
