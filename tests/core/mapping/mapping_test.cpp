// core/mapping: sweep poses follow their submap's optimised pose, ray origins are the lidar's
// position at each point's own time, and the map cloud's normals face the walk.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "armap/mapping/map_cloud.hpp"
#include "armap/mapping/ray_origins.hpp"
#include "armap/mapping/scan_poses.hpp"

namespace armap::mapping {
namespace {

Pose3d yaw_at(double x, double y, double yaw) { return Pose3d::from_xyz_rpy({x, y, 0.0}, 0.0, 0.0, yaw); }

void expect_near(const Pose3d& a, const Pose3d& b, double tol = 1e-9) {
  EXPECT_NEAR((a.translation() - b.translation()).norm(), 0.0, tol);
  EXPECT_NEAR(rotation_angle_between(a.rotation(), b.rotation()), 0.0, tol);
}

TEST(ScanPoses, SweepsMoveWithTheirSubmap) {
  std::vector<Pose3d> odometry;
  for (int i = 0; i < 6; ++i) odometry.push_back(yaw_at(0.5 * i, 0.0, 0.05 * i));
  // Two submaps of three sweeps, each in its middle sweep's frame.
  std::vector<submap::Submap> submaps(2);
  for (int k = 0; k < 2; ++k) {
    submap::Submap& s = submaps[static_cast<std::size_t>(k)];
    s.index = static_cast<std::size_t>(k);
    s.middle = 1;
    s.T_map_submap = odometry[static_cast<std::size_t>(3 * k + 1)];
    for (int i = 0; i < 3; ++i) {
      s.scans.push_back(static_cast<std::size_t>(3 * k + i));
      s.T_submap_scan.push_back(s.T_map_submap.inverse() * odometry[static_cast<std::size_t>(3 * k + i)]);
    }
  }
  // Unchanged submap poses give the odometry back.
  std::vector<Pose3d> same = {submaps[0].T_map_submap, submaps[1].T_map_submap};
  const auto back = scan_poses_from_submaps(submaps, same, odometry);
  for (std::size_t i = 0; i < 6; ++i) expect_near(back[i], odometry[i]);
  // Moving the second submap moves exactly its sweeps, rigidly.
  const Pose3d shift = yaw_at(0.1, -0.2, 0.03);
  std::vector<Pose3d> moved = {submaps[0].T_map_submap, shift * submaps[1].T_map_submap};
  const auto after = scan_poses_from_submaps(submaps, moved, odometry);
  for (std::size_t i = 0; i < 3; ++i) expect_near(after[i], odometry[i]);
  for (std::size_t i = 3; i < 6; ++i) expect_near(after[i], shift * odometry[i]);
}

TEST(ScanPoses, BadInputThrows) {
  std::vector<submap::Submap> submaps(1);
  submaps[0].scans = {0, 9};
  submaps[0].T_submap_scan = {Pose3d{}, Pose3d{}};
  const std::vector<Pose3d> odometry(3);
  EXPECT_THROW(scan_poses_from_submaps(submaps, std::vector<Pose3d>{}, odometry), std::invalid_argument);
  EXPECT_THROW(scan_poses_from_submaps(submaps, std::vector<Pose3d>(1), odometry), std::invalid_argument);
}

TEST(RayOrigins, TheLidarWhereItWasWhenThePointFired) {
  // Walking along x at 1.2 m/s, sweeps every 0.1 s; a lidar 0.2 m ahead of base, 0.5 m up.
  std::vector<TstUs> stamps;
  std::vector<Pose3d> poses;
  for (int i = 0; i < 5; ++i) {
    stamps.push_back(1'000'000'000 + i * 100'000);
    poses.push_back(yaw_at(0.12 * i, 0.0, 0.0));
  }
  const RayOrigins rays(stamps, poses, {Eigen::Vector3d(0.2, 0.0, 0.5), Eigen::Vector3d(0.0, 0.1, 0.3)});
  Scan scan;
  scan.stamp_tst_us = stamps[2];
  for (std::int32_t dt_ms : {-50, 0, 30, 50}) {
    LidarPoint p;
    p.x = 3.0f;
    p.dt_ns = dt_ms * 1'000'000;
    p.lidar_id = 0;
    scan.points.push_back(p);
  }
  LidarPoint other;
  other.lidar_id = 1;
  scan.points.push_back(other);
  LidarPoint unknown;
  unknown.lidar_id = 7;
  scan.points.push_back(unknown);
  std::vector<Eigen::Vector3f> points, origins;
  rays.to_map(2, scan, points, origins);
  ASSERT_EQ(points.size(), 6U);
  EXPECT_NEAR(points[0].x(), 0.24f + 3.0f, 1e-5f);  // the sweep's own pose places the de-skewed points
  const double x0 = 0.24 + 0.2;
  EXPECT_NEAR(origins[0].x(), x0 - 0.06, 1e-5);  // 50 ms earlier: 6 cm behind
  EXPECT_NEAR(origins[1].x(), x0, 1e-5);
  EXPECT_NEAR(origins[2].x(), x0 + 0.036, 1e-5);
  EXPECT_NEAR(origins[3].x(), x0 + 0.06, 1e-5);
  EXPECT_NEAR(origins[0].z(), 0.5, 1e-6);
  EXPECT_NEAR(origins[4].y(), 0.1, 1e-6);
  EXPECT_NEAR(origins[4].z(), 0.3, 1e-6);
  EXPECT_TRUE(std::isnan(origins[5].x()));
  EXPECT_THROW(rays.to_map(9, scan, points, origins), std::invalid_argument);
  expect_near(rays.pose_at(stamps[0] - 1), poses[0]);
  expect_near(rays.pose_at(stamps[4] + 1), poses[4]);
  expect_near(rays.pose_at(stamps[1] + 50'000), yaw_at(0.18, 0.0, 0.0), 1e-9);
}

TEST(RayOrigins, StampsMustIncrease) {
  const std::vector<TstUs> stamps = {10, 10};
  const std::vector<Pose3d> poses(2);
  EXPECT_THROW(RayOrigins(stamps, poses, {}), std::invalid_argument);
  EXPECT_THROW(RayOrigins(stamps, std::vector<Pose3d>(1), {}), std::invalid_argument);
}

TEST(MapCloud, NormalsFaceTheSensorAndCountsAreKept) {
  // A floor seen from above and a wall at x = 2 seen from x < 2.
  std::vector<stable_map::MapPoint> map;
  for (int i = 0; i < 40; ++i) {
    for (int j = 0; j < 40; ++j) {
      stable_map::MapPoint floor{Eigen::Vector3f(0.05f * i - 1.0f, 0.05f * j - 1.0f, -1.3f), 5, static_cast<std::uint32_t>(i)};
      floor.view = Eigen::Vector3f(0.f, 0.6f, 0.8f);
      stable_map::MapPoint wall{Eigen::Vector3f(2.0f, 0.05f * i - 1.0f, 0.05f * j - 1.0f), 4, 3};
      wall.view = Eigen::Vector3f(-0.8f, 0.f, 0.6f);
      map.push_back(floor);
      map.push_back(wall);
    }
  }
  map.push_back({Eigen::Vector3f(40.f, 40.f, 40.f), 1, 1});  // alone: no plane
  MapCloudStats stats;
  const io::PointCloud c = map_cloud(map, {}, &stats);
  ASSERT_EQ(c.size(), map.size());
  EXPECT_EQ(io::point_cloud_problem(c), "");
  EXPECT_EQ(stats.without_normal, 1U);
  for (std::size_t k = 0; k + 1 < map.size(); k += 2) {
    EXPECT_GT(c.normals[k].z(), 0.99f) << k;       // the floor's normal points up, to the sensor
    EXPECT_LT(c.normals[k + 1].x(), -0.99f) << k;  // the wall's back to x < 2
    EXPECT_EQ(c.observations[k], map[k].scans);
  }
  EXPECT_EQ(c.normals.back(), Eigen::Vector3f::Zero());
}

}  // namespace
}  // namespace armap::mapping
