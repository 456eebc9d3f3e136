// TiltedCoverage on a flat floor ray-cast here: an RS-16's 16 beams tilted 25 deg (rig.md's
// lidar_t), 1.6 m above the floor, 2.8 m below the ceiling, walking forward, backwards and sideways.
#include "armap/odometry/tilted_coverage.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <gtest/gtest.h>

namespace armap::odometry {
namespace {

constexpr std::uint8_t kHorizontal = 0, kTilted = 1;
constexpr double kDeg = std::numbers::pi / 180.0;

// One rotation of `lidar` in base: floor at z = -1.6, ceiling at z = +1.2, nothing else.
Scan rotation(std::uint8_t lidar) {
  const Pose3d T_base_lidar = lidar == kTilted ? Pose3d::from_xyz_rpy({0.12, 0, 0.20}, 0, 25 * kDeg, 0)
                                               : Pose3d::from_xyz_rpy({0, 0, 0}, 0, 0, 0);
  Scan s;
  s.frame = ScanFrame::kBase;
  for (int ring = 0; ring < 16; ++ring) {
    const double e = (-15.0 + 2.0 * ring) * kDeg;
    for (int k = 0; k < 1800; ++k) {
      const double a = k * 0.2 * kDeg;
      const Eigen::Vector3d d = T_base_lidar.rotation() * Eigen::Vector3d(std::cos(e) * std::cos(a),
                                                                          std::cos(e) * std::sin(a), std::sin(e));
      const Eigen::Vector3d o = T_base_lidar.translation();
      const double plane = d.z() < 0 ? -1.6 : 1.2;
      if (std::abs(d.z()) < 1e-6) continue;
      const double range = (plane - o.z()) / d.z();
      if (range > 30.0) continue;
      const Eigen::Vector3d q = o + range * d;
      LidarPoint p;
      p.x = static_cast<float>(q.x());
      p.y = static_cast<float>(q.y());
      p.z = static_cast<float>(q.z());
      p.lidar_id = lidar;
      s.points.push_back(p);
    }
  }
  return s;
}

// Walks `metres` facing +x, moving along `direction` (map frame) in 0.1 m sweeps; returns the
// uncovered share around the operator at the end.
double walk(TiltedCoverage& coverage, const Eigen::Vector3d& direction, double metres, const Scan& sweep) {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  for (double d = 0; d <= metres + 1e-9; d += 0.1) {
    position = d * direction;
    coverage.add_sweep(sweep, Pose3d(Eigen::Quaterniond::Identity(), position));
  }
  return coverage.uncovered_share(position);
}

Scan both_lidars() {
  Scan s = rotation(kTilted);
  const Scan h = rotation(kHorizontal);
  s.points.insert(s.points.end(), h.points.begin(), h.points.end());
  return s;
}

TEST(TiltedCoverage, WalkingForwardTheFloorIsSweptBeforeTheOperatorGetsThere) {
  TiltedCoverage coverage(kTilted);
  const Scan sweep = both_lidars();
  // Standing at the start: the fan meets the floor from 1.4 m ahead, so most of the place is not covered.
  coverage.add_sweep(sweep, Pose3d::identity());
  const double at_start = coverage.uncovered_share(Eigen::Vector3d::Zero());
  EXPECT_GT(at_start, 0.5);
  const double after = walk(coverage, Eigen::Vector3d::UnitX(), 6.0, sweep);
  EXPECT_LT(after, 0.1);
  std::printf("uncovered: %.2f standing at the start, %.2f after 6 m forward\n", at_start, after);
}

TEST(TiltedCoverage, WalkingBackwardsTheOperatorStandsWhereItNeverLooked) {
  TiltedCoverage coverage(kTilted);
  const Scan sweep = both_lidars();
  const double after = walk(coverage, -Eigen::Vector3d::UnitX(), 6.0, sweep);
  // Behind, the fan looks up at the ceiling: those points are not the floor.
  EXPECT_GT(after, 0.5);
}

TEST(TiltedCoverage, OnlyTheTiltedLidarsPointsCount) {
  TiltedCoverage coverage(kTilted);
  const Scan horizontal = rotation(kHorizontal);
  const double after = walk(coverage, Eigen::Vector3d::UnitX(), 6.0, horizontal);
  EXPECT_DOUBLE_EQ(after, 1.0);
  EXPECT_EQ(coverage.covered_cells(), 0U);
}

TEST(TiltedCoverage, InvalidParametersThrow) {
  TiltedCoverageParams p;
  p.cell_m = 0;
  EXPECT_THROW(TiltedCoverage(kTilted, p), std::invalid_argument);
  p = {};
  p.min_points = 0;
  EXPECT_THROW(TiltedCoverage(kTilted, p), std::invalid_argument);
}

}  // namespace
}  // namespace armap::odometry
