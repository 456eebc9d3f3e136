// The ground-truth side of the features ablation: SurfaceTruth (edge / planar / none from map
// samples with normals), PoseTimeline and score_scan_features, on a corner of two walls built here.
#include "armap/features/surface_truth.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "armap/features/feature_scoring.hpp"

namespace armap::features {
namespace {

// Walls x = 0 (normal +x) and y = 0 (normal +y), z in [0, 2], sampled every 5 cm.
struct CornerMap {
  std::vector<Eigen::Vector3f> points, normals;
  CornerMap() {
    for (int i = 0; i <= 60; ++i) {
      for (int k = 0; k <= 40; ++k) {
        points.emplace_back(0.0f, 0.05f * static_cast<float>(i), 0.05f * static_cast<float>(k));
        normals.emplace_back(1.0f, 0.0f, 0.0f);
        points.emplace_back(0.05f * static_cast<float>(i), 0.0f, 0.05f * static_cast<float>(k));
        normals.emplace_back(0.0f, 1.0f, 0.0f);
      }
    }
  }
};

TEST(SurfaceTruth, CornerIsEdgeWallIsPlanarAirIsNone) {
  const CornerMap map;
  const SurfaceTruth truth(map.points, map.normals);  // radius 0.155 m
  EXPECT_EQ(truth.classify({0.01, 0.01, 1.0}), SurfaceKind::kEdge);
  EXPECT_EQ(truth.classify({0.0, 0.12, 1.0}), SurfaceKind::kEdge);  // within the radius of the other wall
  EXPECT_EQ(truth.classify({0.0, 0.2, 1.0}), SurfaceKind::kPlanar);
  EXPECT_EQ(truth.classify({1.5, 0.0, 0.5}), SurfaceKind::kPlanar);
  EXPECT_EQ(truth.classify({1.0, 1.0, 1.0}), SurfaceKind::kNone);
  EXPECT_EQ(truth.classify({std::nan(""), 0.0, 0.0}), SurfaceKind::kNone);
  EXPECT_EQ(truth.classify({1e12, 0.0, 0.0}), SurfaceKind::kNone);
}

TEST(SurfaceTruth, RejectsBadInput) {
  const CornerMap map;
  std::vector<Eigen::Vector3f> fewer = map.normals;
  fewer.pop_back();
  EXPECT_THROW(SurfaceTruth(map.points, fewer), std::invalid_argument);
  SurfaceTruthParams p;
  p.radius_m = 0.0;
  EXPECT_THROW(SurfaceTruth(map.points, map.normals, p), std::invalid_argument);
  std::vector<Eigen::Vector3f> far = map.points;
  far[0].x() = 1e9f;
  EXPECT_THROW(SurfaceTruth(far, map.normals), std::invalid_argument);
}

TEST(PoseTimeline, InterpolatesInsideAndRefusesOutside) {
  std::vector<io::TumPose> poses(2);
  poses[0].t_s = 10.0;
  poses[1].t_s = 11.0;
  poses[1].pose = Pose3d::from_xyz_rpy({2.0, 0.0, 0.0}, 0.0, 0.0, 1.0);
  const PoseTimeline timeline(poses);
  Pose3d p;
  ASSERT_TRUE(timeline.at(10.25, p));
  EXPECT_NEAR(p.translation().x(), 0.5, 1e-12);
  EXPECT_NEAR(p.rpy().z(), 0.25, 1e-12);
  EXPECT_FALSE(timeline.at(9.99, p));
  EXPECT_FALSE(timeline.at(11.01, p));
  poses[1].t_s = 10.0;
  EXPECT_THROW(PoseTimeline{poses}, std::invalid_argument);
  EXPECT_THROW(PoseTimeline{{}}, std::invalid_argument);
}

TEST(ScoreScanFeatures, MovesPointsWithThePoseAtTheirOwnTime) {
  const CornerMap map;
  const SurfaceTruth truth(map.points, map.normals);
  // The base moves +1 m in x per second; the lidar sits 0.5 m above the base.
  std::vector<io::TumPose> poses(2);
  poses[0].t_s = 100.0;
  poses[1].t_s = 101.0;
  poses[1].pose = Pose3d::from_xyz_rpy({1.0, 0.0, 0.0}, 0.0, 0.0, 0.0);
  const PoseTimeline timeline(poses);
  const Pose3d T_base_lidar = Pose3d::from_xyz_rpy({0.0, 0.0, 0.5}, 0.0, 0.0, 0.0);
  ScanFeatures f;
  LidarPoint corner;  // at t = 100.5 s the base is at x = 0.5: the corner (0, 0, 1) is x = -0.5
  corner.x = -0.5f;
  corner.z = 0.5f;
  corner.dt_ns = 500'000'000;
  f.edges.push_back(corner);
  LidarPoint wall = corner;  // (0, 1, 1) at t = 100.5: on wall x = 0 only
  wall.y = 1.0f;
  f.edges.push_back(wall);
  f.planars.push_back(wall);
  LidarPoint late = corner;
  late.dt_ns = 2'000'000'000;  // after the trajectory
  f.planars.push_back(late);
  FeatureScore score;
  score_scan_features(f, 100'000'000, T_base_lidar, timeline, truth, score);
  EXPECT_EQ(score.edges, 2u);
  EXPECT_EQ(score.edges_true, 1u);
  EXPECT_EQ(score.edges_on_plane, 1u);
  EXPECT_EQ(score.planars, 1u);
  EXPECT_EQ(score.planars_true, 1u);
  EXPECT_EQ(score.no_pose, 1u);
  EXPECT_DOUBLE_EQ(score.false_edge_fraction(), 0.5);
  EXPECT_DOUBLE_EQ(score.false_planar_fraction(), 0.0);
}

}  // namespace
}  // namespace armap::features
