// The global optimisation on synthetic submaps of a box room (floor, ceiling, four walls and a
// pillar, points every 0.1 m): a drifted loop the pose graph closes, a misaligned pair the
// point-to-plane terms pull together, a known mount error of a second lidar recovered with a
// covariance that holds it, the first pose fixed, and the bad inputs refused.
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "armap/global_opt/global_optimizer.hpp"
#include "armap/global_opt/mount_report.hpp"
#include "armap/global_opt/plane_fit.hpp"

namespace armap::global_opt {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Points of the room's surfaces on a 0.1 m grid (offset by `shift` along the grid), in the world.
std::vector<Eigen::Vector3d> room_points(double shift) {
  std::vector<Eigen::Vector3d> out;
  const auto grid = [&](double lo_u, double hi_u, double lo_v, double hi_v, auto place) {
    for (double u = lo_u + shift; u < hi_u; u += 0.1) {
      for (double v = lo_v + shift; v < hi_v; v += 0.1) out.push_back(place(u, v));
    }
  };
  grid(-6, 6, -5, 5, [](double u, double v) { return Eigen::Vector3d(u, v, 0.0); });  // floor
  grid(-6, 6, -5, 5, [](double u, double v) { return Eigen::Vector3d(u, v, 3.0); });  // ceiling
  for (const double x : {-6.0, 6.0}) grid(-5, 5, 0, 3, [x](double u, double v) { return Eigen::Vector3d(x, u, v); });
  for (const double y : {-5.0, 5.0}) grid(-6, 6, 0, 3, [y](double u, double v) { return Eigen::Vector3d(u, y, v); });
  // Pillars, so that the room is not symmetric and every direction is held inside one submap.
  for (const Eigen::Vector2d& c : {Eigen::Vector2d(1.5, -0.25), Eigen::Vector2d(-3.0, 2.0), Eigen::Vector2d(3.0, -3.0)}) {
    for (const double dx : {-0.5, 0.5}) {
      grid(c.y() - 0.5, c.y() + 0.5, 0, 3, [&](double u, double v) { return Eigen::Vector3d(c.x() + dx, u, v); });
    }
    for (const double dy : {-0.5, 0.5}) {
      grid(c.x() - 0.5, c.x() + 0.5, 0, 3, [&](double u, double v) { return Eigen::Vector3d(u, c.y() + dy, v); });
    }
  }
  return out;
}

struct Rig {
  Pose3d T_base_used = Pose3d::from_xyz_rpy({0.12, 0.0, 0.20}, 0.0, 25 * kDeg, 0.0);  // the rig file's
  Pose3d T_base_true = T_base_used;  // where the tilted lidar really is
};

// A submap of one sweep at world pose T_true, placed at T_est (the odometry's): lidar 0's points
// exact, lidar 1's as they come out through the used mount when the lidar is at the true one.
submap::Submap room_submap(std::size_t index, const Pose3d& T_true, const Pose3d& T_est, const Rig& rig,
                           bool tilted, std::mt19937& rng) {
  static const std::vector<Eigen::Vector3d> world0 = room_points(0.0), world1 = room_points(0.05);
  std::normal_distribution<double> noise(0.0, 0.002);
  submap::Submap s;
  s.index = index;
  s.first_scan = index;
  s.scans = {index};
  s.scan_stamps_tst_us = {static_cast<TstUs>(index) * 1'000'000};
  s.T_submap_scan = {Pose3d{}};
  s.T_map_submap = T_est;
  s.path_m = 3.0 * static_cast<double>(index);
  const Pose3d inv = T_true.inverse();
  const Pose3d T_mount_error = rig.T_base_used * rig.T_base_true.inverse();
  const auto add = [&](const std::vector<Eigen::Vector3d>& world, std::uint8_t lidar, const Pose3d& through) {
    const std::size_t begin = s.points.size();
    for (const Eigen::Vector3d& w : world) {
      const Eigen::Vector3d p = inv * w;
      if (p.norm() > 6.0) continue;
      const Eigen::Vector3d n(noise(rng), noise(rng), noise(rng));
      s.points.push_back((through * p + n).cast<float>());
      s.point_scan.push_back(0.0f);
    }
    s.lidars.push_back({lidar, begin, s.points.size()});
  };
  add(world0, 0, Pose3d{});
  if (tilted) add(world1, 1, T_mount_error);
  return s;
}

double translation_error(const Pose3d& a, const Pose3d& b) { return (a.inverse() * b).translation().norm(); }
double rotation_error_deg(const Pose3d& a, const Pose3d& b) {
  return rotation_angle_between(a.rotation(), b.rotation()) / kDeg;
}

TEST(PlaneFit, RejectsANeighbourhoodWithAPointOffThePlane) {
  std::vector<Eigen::Vector3f> pts = {{0, 0, 0}, {0.4f, 0, 0}, {0, 0.4f, 0}, {0.4f, 0.4f, 0}, {0.2f, 0.2f, 0.05f}};
  const auto plane = fit_plane(pts, 0.1);
  ASSERT_TRUE(plane);
  EXPECT_NEAR(std::abs(plane->normal.z()), 1.0, 1e-3);
  pts[4].z() = 0.3f;  // more than 0.1 m off the best plane through the five
  EXPECT_FALSE(fit_plane(pts, 0.1));
  EXPECT_FALSE(fit_plane(std::span(pts).first(2), 0.1));
  const std::vector<Eigen::Vector3f> line = {{0, 0, 0}, {0.1f, 0, 0}, {0.2f, 0, 0}, {0.3f, 0, 0}, {0.4f, 0, 0}};
  EXPECT_FALSE(fit_plane(line, 0.1));
}

TEST(GlobalOpt, PoseGraphRemovesTheDriftOfALoop) {
  // A square of 16 submaps, 2 m apart; the odometry turns 0.2 deg too far at every step and
  // stretches by 1 % (about its edges' sigmas), so it comes back 0.2 m off; one loop edge (the
  // truth) closes it.
  std::vector<Pose3d> truth;
  for (int i = 0; i < 16; ++i) {
    const int side = i / 4, k = i % 4;
    const double yaw = side * std::numbers::pi / 2;
    Eigen::Vector3d corner[4] = {{0, 0, 0}, {8, 0, 0}, {8, 8, 0}, {0, 8, 0}};
    const Eigen::Vector3d dir(std::cos(yaw), std::sin(yaw), 0);
    truth.push_back(Pose3d::from_xyz_rpy(corner[side] + dir * (2.0 * k), 0, 0, yaw));
  }
  std::vector<submap::Submap> submaps(truth.size());
  Pose3d drifted = truth[0];
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (i > 0) {
      const Pose3d step = truth[i - 1].inverse() * truth[i];
      drifted = drifted * Pose3d(step.rotation() * so3_exp({0, 0, 0.2 * kDeg}), step.translation() * 1.01);
    }
    submaps[i].index = i;
    submaps[i].T_map_submap = drifted;
    submaps[i].path_m = 2.0 * static_cast<double>(i);
  }
  const double before = translation_error(submaps.back().T_map_submap, truth.back());
  ASSERT_GT(before, 0.15);
  LoopEdge loop{0, 15, truth[0].inverse() * truth[15], Matrix6d::Identity() * 1e4};
  GlobalOptParams p;
  p.point_to_plane = false;
  const auto odometry = odometry_edges(submaps);
  const GlobalOptResult r = optimise(submaps, odometry, std::span(&loop, 1), p);
  ASSERT_EQ(r.T_map_submap.size(), truth.size());
  double worst = 0, worst_before = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    worst = std::max(worst, translation_error(r.T_map_submap[i], truth[i]));
    worst_before = std::max(worst_before, translation_error(submaps[i].T_map_submap, truth[i]));
  }
  EXPECT_LT(translation_error(r.T_map_submap.back(), truth.back()), 0.02) << "before " << before;
  // The odometry's bias bends the square between the fixed ends: less, not away.
  EXPECT_LT(worst, 0.75 * worst_before) << "before " << worst_before;
  // The first pose is the gauge.
  EXPECT_EQ(r.T_map_submap[0].translation(), submaps[0].T_map_submap.translation());
  EXPECT_EQ(r.T_map_submap[0].rotation().coeffs(), submaps[0].T_map_submap.rotation().coeffs());
}

TEST(GlobalOpt, PointToPlanePullsAMisalignedPairTogether) {
  std::mt19937 rng(1);
  const Rig rig;
  const Pose3d T0 = Pose3d::from_xyz_rpy({-2, -1, 1.2}, 0, 0, 0.3);
  const Pose3d T1 = Pose3d::from_xyz_rpy({1, 1, 1.2}, 0, 0, 0.9);
  // The odometry put the second submap 6 cm and 0.35 deg off (two sigmas of its edge).
  const Pose3d T1_est = T1 * Pose3d::from_xyz_rpy({0.04, -0.03, 0.03}, 0.1 * kDeg, -0.2 * kDeg, 0.25 * kDeg);
  std::vector<submap::Submap> submaps = {room_submap(0, T0, T0, rig, false, rng),
                                         room_submap(1, T1, T1_est, rig, false, rng)};
  const auto odometry = odometry_edges(submaps);  // 3 m apart: sigma 3 cm, 0.17 deg
  GlobalOptParams p;
  const GlobalOptResult pg = [&] {
    GlobalOptParams q = p;
    q.point_to_plane = false;
    return optimise(submaps, odometry, {}, q);
  }();
  const GlobalOptResult r = optimise(submaps, odometry, {}, p);
  const Pose3d rel_true = T0.inverse() * T1;
  EXPECT_GT(translation_error(pg.T_map_submap[0].inverse() * pg.T_map_submap[1], rel_true), 0.05);
  EXPECT_LT(translation_error(r.T_map_submap[0].inverse() * r.T_map_submap[1], rel_true), 0.003);
  EXPECT_LT(rotation_error_deg(r.T_map_submap[0].inverse() * r.T_map_submap[1], rel_true), 0.05);
  ASSERT_EQ(r.outer.size(), 3U);
  EXPECT_GT(r.outer[0].plane_terms, 200U);
  EXPECT_EQ(r.T_map_submap[0].translation(), T0.translation());
}

TEST(GlobalOpt, RecoversAKnownMountErrorWithACovarianceThatHoldsIt) {
  std::mt19937 rng(2);
  Rig rig;
  // The tilted lidar is 8 / -5 / 6 mm and 0.3 / -0.2 / 0.25 deg away from where the rig file says.
  rig.T_base_true = rig.T_base_used * Pose3d::from_xyz_rpy({0.008, -0.005, 0.006}, 0.3 * kDeg, -0.2 * kDeg, 0.25 * kDeg);
  std::vector<submap::Submap> submaps;
  for (std::size_t i = 0; i < 6; ++i) {
    const double yaw = static_cast<double>(i) * 1.1;
    const Pose3d T = Pose3d::from_xyz_rpy({-3.0 + 1.2 * static_cast<double>(i), -2.0 + 0.6 * static_cast<double>(i % 3), 1.2},
                                          0, 0, yaw);
    submaps.push_back(room_submap(i, T, T, rig, true, rng));
  }
  GlobalOptParams p;
  p.estimate_mount = true;
  p.mount.T_base_lidar = rig.T_base_used;
  const GlobalOptResult r = optimise(submaps, odometry_edges(submaps), {}, p);
  ASSERT_TRUE(r.mount);
  const MountEstimate& m = *r.mount;
  ASSERT_TRUE(m.covariance_ok);
  EXPECT_GT(m.terms, 1000U);
  EXPECT_LT(translation_error(m.T_base_lidar, rig.T_base_true), 0.002);
  EXPECT_LT(rotation_error_deg(m.T_base_lidar, rig.T_base_true), 0.03);
  // The error of delta, per axis, inside 4 sigma (and sigma is not vacuous: below 2 mm / 0.05 deg).
  const Pose3d true_delta = rig.T_base_used.inverse() * rig.T_base_true;
  const Pose3d err = true_delta.inverse() * m.delta;
  Vector6d e;
  e << so3_log(err.rotation()), err.translation();
  for (int k = 0; k < 6; ++k) {
    EXPECT_LT(std::abs(e(k)), 4 * m.sigma(k) + 2e-4) << "axis " << k << " sigma " << m.sigma(k);
    EXPECT_GT(m.sigma(k), 0.0);
    EXPECT_LT(m.sigma(k), k < 3 ? 0.05 * kDeg : 0.002);
  }
  const std::string yaml = mounts_yaml("lidar_t", rig.T_base_used, m);
  EXPECT_NE(yaml.find("imu_rotation: not_observable"), std::string::npos);
  const std::string fragment = mount_rig_fragment("lidar_t", m);
  EXPECT_NE(fragment.find("  - id: lidar_t\n    T_base_lidar:\n      xyz: ["), std::string::npos);
}

TEST(GlobalOpt, OneSubmapStaysWhereItIsAndGivesNoMount) {
  std::mt19937 rng(3);
  const Rig rig;
  const Pose3d T = Pose3d::from_xyz_rpy({0.5, 0.2, 1.2}, 0, 0, 0.4);
  const std::vector<submap::Submap> submaps = {room_submap(0, T, T, rig, false, rng)};
  GlobalOptParams p;
  p.estimate_mount = true;  // no tilted-lidar point: no mount term
  p.mount.T_base_lidar = rig.T_base_used;
  const GlobalOptResult r = optimise(submaps, {}, {}, p);
  ASSERT_EQ(r.T_map_submap.size(), 1U);
  EXPECT_EQ(r.T_map_submap[0].translation(), T.translation());
  ASSERT_TRUE(r.mount);
  EXPECT_EQ(r.mount->terms, 0U);
  EXPECT_FALSE(r.mount->covariance_ok);
}

TEST(GlobalOpt, ScanPosesComposeTheSubmapPoseWithEachSweepsPoseInIt) {
  submap::Submap s;
  s.scans = {4, 5};
  s.scan_stamps_tst_us = {40, 50};
  s.T_submap_scan = {Pose3d::from_xyz_rpy({-0.1, 0, 0}, 0, 0, 0), Pose3d{}};
  const std::vector<Pose3d> T = {Pose3d::from_xyz_rpy({1, 2, 3}, 0, 0, std::numbers::pi / 2)};
  const auto poses = scan_poses(std::span(&s, 1), T);
  ASSERT_EQ(poses.size(), 2U);
  EXPECT_EQ(poses[0].scan, 4U);
  EXPECT_EQ(poses[0].stamp_tst_us, 40);
  EXPECT_NEAR((poses[0].T_map_base.translation() - Eigen::Vector3d(1, 1.9, 3)).norm(), 0.0, 1e-12);
  EXPECT_THROW(scan_poses(std::span(&s, 1), {}), std::invalid_argument);
}

TEST(GlobalOpt, BlendedScanPosesMoveLinearlyBetweenTheSubmapsCorrections) {
  // Two submaps of three sweeps 1 m apart each, middles at x = 1 and x = 4; the second is moved
  // 0.3 m in y by the optimisation, the first not.
  std::vector<submap::Submap> submaps(2);
  for (std::size_t i = 0; i < 2; ++i) {
    submap::Submap& s = submaps[i];
    s.index = i;
    s.middle = 1;
    for (std::size_t j = 0; j < 3; ++j) {
      s.scans.push_back(3 * i + j);
      s.scan_stamps_tst_us.push_back(static_cast<TstUs>(3 * i + j) * 1'000'000);
      s.T_submap_scan.push_back(Pose3d::from_xyz_rpy({static_cast<double>(j) - 1.0, 0, 0}, 0, 0, 0));
    }
    s.stamp_tst_us = s.scan_stamps_tst_us[1];
    s.T_map_submap = Pose3d::from_xyz_rpy({1.0 + 3.0 * static_cast<double>(i), 0, 0}, 0, 0, 0);
  }
  const std::vector<Pose3d> T = {submaps[0].T_map_submap,
                                 Pose3d::from_xyz_rpy({4.0, 0.3, 0}, 0, 0, 0)};
  const auto rigid = scan_poses(submaps, T);
  const auto blended = scan_poses_blended(submaps, T);
  ASSERT_EQ(blended.size(), 6U);
  // Sweep 2 (x = 2) is a third of the way from the first middle (x = 1, stamp 1 s) to the second
  // (x = 4, stamp 4 s): a third of the correction. Rigidly it had none.
  EXPECT_NEAR(blended[2].T_map_base.translation().y(), 0.1, 1e-9);
  EXPECT_NEAR(rigid[2].T_map_base.translation().y(), 0.0, 1e-12);
  // Sweep 3 (x = 3): two thirds; the middles and the ends keep their submap's correction.
  EXPECT_NEAR(blended[3].T_map_base.translation().y(), 0.2, 1e-9);
  EXPECT_NEAR(blended[1].T_map_base.translation().y(), 0.0, 1e-12);
  EXPECT_NEAR(blended[4].T_map_base.translation().y(), 0.3, 1e-12);
  EXPECT_NEAR(blended[5].T_map_base.translation().y(), 0.3, 1e-12);
  EXPECT_NEAR(blended[0].T_map_base.translation().y(), 0.0, 1e-12);
}

TEST(GlobalOpt, BadInputsThrowClearly) {
  std::vector<submap::Submap> submaps(3);
  for (std::size_t i = 0; i < 3; ++i) {
    submaps[i].index = i;
    submaps[i].T_map_submap = Pose3d::from_xyz_rpy({static_cast<double>(i), 0, 0}, 0, 0, 0);
  }
  const auto odometry = odometry_edges(submaps);
  const auto message = [&](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  GlobalOptParams p;
  p.point_to_plane = false;
  const LoopEdge unknown{0, 7, Pose3d{}, Matrix6d::Identity()};
  EXPECT_NE(message([&] { optimise(submaps, odometry, std::span(&unknown, 1), p); }).find("submap 0 and 7 of 3"),
            std::string::npos);
  const LoopEdge self{1, 1, Pose3d{}, Matrix6d::Identity()};
  EXPECT_NE(message([&] { optimise(submaps, odometry, std::span(&self, 1), p); }).find("to itself"), std::string::npos);
  LoopEdge singular{0, 2, Pose3d{}, Matrix6d::Zero()};
  EXPECT_NE(message([&] { optimise(submaps, odometry, std::span(&singular, 1), p); }).find("positive definite"),
            std::string::npos);
  LoopEdge nan_pose{0, 2, Pose3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d{std::numeric_limits<double>::quiet_NaN(), 0, 0}), Matrix6d::Identity()};
  EXPECT_NE(message([&] { optimise(submaps, odometry, std::span(&nan_pose, 1), p); }).find("non-finite pose"),
            std::string::npos);
  auto broken = submaps;
  broken[1].T_map_submap = Pose3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d{0, std::numeric_limits<double>::infinity(), 0});
  EXPECT_NE(message([&] { optimise(broken, odometry, {}, p); }).find("submap 1 has a non-finite pose"),
            std::string::npos);
  EXPECT_THROW(odometry_edges(broken), std::invalid_argument);
  EXPECT_THROW(optimise({}, {}, {}, p), std::invalid_argument);
  GlobalOptParams mount_alone = p;
  mount_alone.estimate_mount = true;
  EXPECT_NE(message([&] { optimise(submaps, odometry, {}, mount_alone); }).find("needs point_to_plane"),
            std::string::npos);
  GlobalOptParams bad_weight = p;
  bad_weight.pose_weight = 0;
  EXPECT_THROW(optimise(submaps, odometry, {}, bad_weight), std::invalid_argument);
}

}  // namespace
}  // namespace armap::global_opt
