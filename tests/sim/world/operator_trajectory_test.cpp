// The operator's walk: smooth (C2), bounded, standing exactly still at stops, consistent with
// the IMU signals derived from it, deterministic, and shaped as the brief asks (loops, stops).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "armap/types/pose.hpp"
#include "armap/sim/world/operator_trajectory.hpp"
#include "armap/sim/world/scene.hpp"

namespace armap::sim {
namespace {

const Eigen::Vector3d kGravity(0.0, 0.0, -9.80665);

class Trajectory : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override { scene_ = load_scene(scene_path(GetParam())); }
  Scene scene_;
};

TEST_P(Trajectory, DeterministicForASeed) {
  const OperatorTrajectory a(scene_, 11, 100.0), b(scene_, 11, 100.0), c(scene_, 12, 100.0);
  bool differs = false;
  for (double t = 0.0; t <= 100.0; t += 0.731) {
    const Pose3d pa = a.pose(t), pb = b.pose(t), pc = c.pose(t);
    ASSERT_EQ(pa.translation(), pb.translation());
    ASSERT_EQ(pa.rotation().coeffs(), pb.rotation().coeffs());
    differs = differs || (pa.translation() - pc.translation()).norm() > 1e-3;
  }
  EXPECT_TRUE(differs) << "another seed should give another gait and pace";
  ASSERT_EQ(a.stops().size(), b.stops().size());
}

TEST_P(Trajectory, SmoothAndWithinWalkingLimits) {
  const double duration = 400.0;
  const OperatorTrajectory traj(scene_, 3, duration);
  // Position sampled every 10 ms; acceleration by second differences. Walking's largest
  // jerk is the vertical bob, A (2 pi f)^3 ~ 0.023 m * (11.3 /s)^3 ~ 34 m/s^3; 80 m/s^3 bounds
  // it with margin, while a kink in velocity (a jump in acceleration) would show as
  // |delta a| ~ |delta v| / dt, orders of magnitude above.
  const double dt = 0.01;
  Eigen::Vector3d p_prev2 = traj.pose(0.0).translation(), p_prev = traj.pose(dt).translation();
  Eigen::Vector3d a_prev = Eigen::Vector3d::Zero();
  bool have_a = false;
  double max_speed = 0.0, max_jerk = 0.0, max_accel = 0.0;
  for (double t = 2 * dt; t <= duration; t += dt) {
    const Eigen::Vector3d p = traj.pose(t).translation();
    const Eigen::Vector3d v = (p - p_prev2) / (2 * dt);
    const Eigen::Vector3d a = (p - 2 * p_prev + p_prev2) / (dt * dt);
    max_speed = std::max(max_speed, v.norm());
    max_accel = std::max(max_accel, a.norm());
    if (have_a) max_jerk = std::max(max_jerk, (a - a_prev).norm() / dt);
    a_prev = a;
    have_a = true;
    p_prev2 = p_prev;
    p_prev = p;
  }
  EXPECT_LT(max_speed, 1.5);
  EXPECT_GT(max_speed, 1.1);
  EXPECT_LT(max_accel, 5.0);
  EXPECT_LT(max_jerk, 80.0);
  // Height: base height plus a ~2 cm bob.
  for (double t = 0.0; t <= duration; t += 0.37) {
    EXPECT_NEAR(traj.pose(t).translation().z(), scene_.base_height_m, 0.03);
  }
}

TEST_P(Trajectory, StandsExactlyStillAtStops) {
  const OperatorTrajectory traj(scene_, 5, 300.0);
  ASSERT_FALSE(traj.stops().empty());
  for (const StopInterval& stop : traj.stops()) {
    ASSERT_GT(stop.t_end_s, stop.t_begin_s);
    const Pose3d at_begin = traj.pose(stop.t_begin_s);
    for (double t = stop.t_begin_s + 0.002; t < std::min(stop.t_end_s, traj.duration_s()) - 0.002; t += 0.25) {
      const Kinematics k = traj.kinematics(t);
      EXPECT_EQ(k.velocity_world, Eigen::Vector3d::Zero());
      EXPECT_EQ(k.omega_base, Eigen::Vector3d::Zero());
      EXPECT_EQ(k.T_world_base.translation(), at_begin.translation());
      // Standing, the accelerometer reads gravity only: +9.80665 along the (level) base z.
      EXPECT_NEAR(k.specific_force_base.norm(), 9.80665, 1e-6);
    }
    // Moving right before and after.
    if (stop.t_begin_s > 1.0) {
      EXPECT_GT(traj.kinematics(stop.t_begin_s - 0.5).velocity_world.norm(), 0.01);
    }
    if (stop.t_end_s < traj.duration_s() - 1.0) {
      EXPECT_GT(traj.kinematics(stop.t_end_s + 0.5).velocity_world.norm(), 0.01);
    }
  }
}

TEST_P(Trajectory, HeadingFollowsThePath) {
  const OperatorTrajectory traj(scene_, 6, 200.0);
  int checked = 0;
  for (double t = 0.0; t < 200.0; t += 0.5) {
    const Kinematics k = traj.kinematics(t);
    const Eigen::Vector2d v = k.velocity_world.head<2>();
    if (v.norm() < 1.0) continue;
    const double yaw = k.T_world_base.rpy().z();
    double diff = std::atan2(v.y(), v.x()) - yaw;
    diff = std::atan2(std::sin(diff), std::cos(diff));
    // Torso wobble (~2 deg) plus the sway's share of the velocity direction.
    EXPECT_LT(std::abs(diff), 8.0 * std::numbers::pi / 180.0) << "t = " << t;
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST_P(Trajectory, GyroIntegratesToTheOrientationChange) {
  const OperatorTrajectory traj(scene_, 7, 200.0);
  for (const double t0 : {5.0, 33.0, 71.0, 120.0}) {
    const double h = 0.001;
    Eigen::Quaterniond q = traj.pose(t0).rotation();
    // Midpoint rule on the body rate.
    for (double t = t0; t < t0 + 10.0 - 1e-9; t += h)
      q = (q * so3_exp(traj.kinematics(t + 0.5 * h).omega_base * h)).normalized();
    const double err_deg = rotation_angle_between(q, traj.pose(t0 + 10.0).rotation()) * 180.0 / std::numbers::pi;
    EXPECT_LT(err_deg, 0.1) << "t0 = " << t0;
  }
}

TEST_P(Trajectory, AccelerometerIntegratesToThePositionChange) {
  const OperatorTrajectory traj(scene_, 8, 200.0);
  for (const double t0 : {4.0, 27.5, 66.0, 133.0}) {
    const double h = 0.001;
    Eigen::Vector3d p = traj.pose(t0).translation(), v = traj.kinematics(t0).velocity_world;
    auto accel = [&](double t) {
      const Kinematics k = traj.kinematics(t);
      return Eigen::Vector3d(k.T_world_base.rotation() * k.specific_force_base + kGravity);
    };
    // Velocity-Verlet style with midpoint acceleration.
    Eigen::Vector3d a0 = accel(t0);
    for (double t = t0; t < t0 + 2.0 - 1e-9; t += h) {
      const Eigen::Vector3d a1 = accel(t + h);
      p += v * h + (2.0 * a0 + a1) * (h * h / 6.0);
      v += 0.5 * (a0 + a1) * h;
      a0 = a1;
    }
    EXPECT_LT((p - traj.pose(t0 + 2.0).translation()).norm(), 0.01) << "t0 = " << t0;
  }
}

TEST_P(Trajectory, RouteRepeatsWithinFourMinutesAndStopsRegularly) {
  const OperatorTrajectory traj(scene_, 9, 600.0);
  const auto& stops = traj.stops();
  ASSERT_GE(stops.size(), 4u);
  // The lap time: the first stop's waypoint comes round again.
  double lap_s = 0.0;
  for (std::size_t i = 1; i < stops.size(); ++i)
    if (stops[i].waypoint_index == stops[0].waypoint_index) {
      lap_s = stops[i].t_begin_s - stops[0].t_begin_s;
      break;
    }
  EXPECT_GE(lap_s, 120.0);
  EXPECT_LE(lap_s, 240.0);
  // Stops every ~15-25 m of walking (camera captures).
  for (std::size_t i = 1; i < stops.size(); ++i) {
    const double gap_m = traj.distance_m(stops[i].t_begin_s) - traj.distance_m(stops[i - 1].t_begin_s);
    EXPECT_GE(gap_m, 10.0) << i;
    EXPECT_LE(gap_m, 30.0) << i;
    EXPECT_GE(stops[i].t_end_s - stops[i].t_begin_s, 3.0 - 1e-9);
    EXPECT_LE(stops[i].t_end_s - stops[i].t_begin_s, 5.0 + 1e-9);
  }
}

// The office is the 60 s default run: it must hold a loop closure and two camera stops.
TEST(OfficeTrajectory, FirstMinuteHasALoopAndTwoStops) {
  const Scene scene = load_scene(scene_path("office"));
  const OperatorTrajectory traj(scene, 1, 60.0);
  int stops_in_minute = 0;
  for (const auto& s : traj.stops()) stops_in_minute += s.t_begin_s < 60.0 ? 1 : 0;
  EXPECT_GE(stops_in_minute, 2);
  // A revisit: back within 0.5 m of an earlier position after walking >= 25 m, all in 60 s.
  bool loop = false;
  for (double t1 = 0.0; t1 < 60.0 && !loop; t1 += 0.5)
    for (double t2 = t1 + 1.0; t2 <= 60.0 && !loop; t2 += 0.1)
      loop = traj.distance_m(t2) - traj.distance_m(t1) > 25.0 &&
             (traj.pose(t2).translation() - traj.pose(t1).translation()).head<2>().norm() < 0.5;
  EXPECT_TRUE(loop);
  EXPECT_LE(traj.distance_m(60.0), 75.0);
}

INSTANTIATE_TEST_SUITE_P(Scenes, Trajectory, ::testing::Values("office", "campus", "outdoor"));

}  // namespace
}  // namespace armap::sim
