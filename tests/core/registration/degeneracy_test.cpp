#include "armap/registration/degeneracy.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "armap/registration/scan_to_map.hpp"
#include "synthetic_scene.hpp"

namespace armap::registration {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(SolveRemapped, LeavesAnUnconstrainedDirectionAlone) {
  Matrix6d H = Matrix6d::Identity() * 100.0;
  H(3, 3) = 0.0;  // translation x: nothing constrains it
  Vector6d g;
  g << 1, 2, 3, 4, 5, 6;
  const RemappedStep s = solve_remapped(H, g, 100.0, 1.0, 0.005);
  EXPECT_EQ(s.degenerate_directions, 1);
  EXPECT_EQ(s.delta(3), 0.0);
  EXPECT_NEAR(s.delta(4), -5.0 / 100.0, 1e-12);
  EXPECT_NEAR(s.eigenvalues(0), 0.0, 1e-12);
  EXPECT_NEAR(s.eigenvalues(5), 1.0, 1e-12);
}

TEST(SolveRemapped, NormalisesByMatchCountAndLeverArm) {
  // The same geometry with 10x the matches and a 10x lever arm gives the same normalised spectrum.
  Matrix6d H = Matrix6d::Identity();
  H.topLeftCorner<3, 3>() *= 25.0;  // rotation rows carry r^2 with r = 5 m
  const Vector6d g = Vector6d::Zero();
  const RemappedStep a = solve_remapped(H, g, 1.0, 5.0, 0.005);
  const RemappedStep b = solve_remapped(10.0 * H, g, 10.0, 5.0, 0.005);
  EXPECT_TRUE(a.eigenvalues.isApprox(Vector6d::Ones(), 1e-12));
  EXPECT_TRUE(b.eigenvalues.isApprox(a.eigenvalues, 1e-12));
}

TEST(SolveRemapped, BadInputGivesNoStep) {
  const RemappedStep s = solve_remapped(Matrix6d::Identity(), Vector6d::Ones(), 0.0, 1.0, 0.005);
  EXPECT_EQ(s.degenerate_directions, 6);
  EXPECT_TRUE(s.delta.isZero());
}

// An 80 m corridor's planar map and a noise-free scan of it from `truth`, the grids offset by half a
// spacing so no scan point lies on a map point.
struct CorridorCase {
  FeatureMap map;
  Pose3d truth = Pose3d::from_xyz_rpy({2.0, 0.1, 1.3}, 0.01, 0.02, 0.05);
  testing::FeatureScene scan;
  CorridorCase() {
    map.insert(FeatureKind::kPlanar, testing::make_corridor(80.0, 0.1, 0.0).planars_map);
    scan = testing::observe(testing::make_corridor(80.0, 0.1, 0.5), truth, 25.0, 0.0, 3, 1);
  }
};

// The corridor: two parallel walls, floor and ceiling, no end walls. Translation along the
// corridor (map x) is unobservable: it must be flagged and stay at the prior, while the other five
// directions converge to the truth.
TEST(Corridor, TranslationAlongTheAxisIsFlaggedAndKeepsThePrior) {
  const CorridorCase c;
  const FeatureMap& map = c.map;
  const Pose3d& truth = c.truth;
  const testing::FeatureScene& scan = c.scan;
  const Pose3d prior(so3_exp(Eigen::Vector3d(1.0, -2.0, 3.0).normalized() * 3.0 * kDeg) * truth.rotation(),
                     truth.translation() + Eigen::Vector3d(0.25, -0.1, 0.08));
  ScanToMapRegistration reg;
  const RegistrationResult r = reg.align(map, scan.edges_map, scan.planars_map, prior);
  EXPECT_TRUE(r.converged);
  EXPECT_TRUE(r.degenerate);
  EXPECT_EQ(r.degenerate_directions, 1);
  // The weak eigenvector is the corridor axis (translation x in the scaled coordinates).
  EXPECT_GT(std::abs(r.eigenvectors(3, 0)), 0.999);
  // The kept eigenvectors carry a little of x (< 1e-3, through planes fitted across the floor-wall
  // corners), so x may move by far less than a millimetre while the prior was 25 cm off.
  EXPECT_NEAR(r.T_map_base.translation().x(), prior.translation().x(), 1e-3);
  // The other five directions converge from 10 cm / 8 cm / 3 degrees off. Bounds as in the room tests
  // with noise: nearest-neighbour mismatches at the corners (1.1 cm residual RMS here without noise)
  // bias the estimate by ~1 mm and 0.03 degrees in this narrow corridor, where corners are many.
  EXPECT_NEAR(r.T_map_base.translation().y(), truth.translation().y(), 3e-3);
  EXPECT_NEAR(r.T_map_base.translation().z(), truth.translation().z(), 3e-3);
  EXPECT_LT(rotation_angle_between(r.T_map_base.rotation(), truth.rotation()) / kDeg, 0.05);
}

// With a motion prior (the odometry's filter) the scan and the prior are weighed: along the axis,
// where the scan has almost no information, the answer is the prior's mean even when the initial
// pose is elsewhere; across it the scan outweighs a loose prior; and the scan's own marginal sigma
// along the axis says how little it knew there.
TEST(Corridor, WithAPriorTheAxisFollowsThePriorAndTheRestFollowsTheScan) {
  const CorridorCase c;
  const FeatureMap& map = c.map;
  const Pose3d& truth = c.truth;
  const testing::FeatureScene& scan = c.scan;
  PosePrior prior;
  prior.mean = Pose3d(truth.rotation(), truth.translation() + Eigen::Vector3d(0.04, 0.06, -0.05));
  prior.information.diagonal() << 1 / (0.01 * 0.01), 1 / (0.01 * 0.01), 1 / (0.01 * 0.01),  // rad
      1 / (0.02 * 0.02), 1 / (0.1 * 0.1), 1 / (0.1 * 0.1);                                   // m
  const Pose3d initial(truth.rotation(), truth.translation() + Eigen::Vector3d(-0.2, 0.0, 0.0));
  ScanToMapRegistration reg;
  const RegistrationResult r = reg.align(map, scan.edges_map, scan.planars_map, initial, &prior);
  EXPECT_TRUE(r.converged);
  EXPECT_TRUE(r.degenerate);
  // Along the axis: the prior's 4 cm error is kept (the scan cannot correct it), not the initial 20 cm.
  EXPECT_NEAR(r.T_map_base.translation().x(), prior.mean.translation().x(), 3e-3);
  // Across: the scan wins over the prior's 6 / 5 cm error.
  EXPECT_NEAR(r.T_map_base.translation().y(), truth.translation().y(), 3e-3);
  EXPECT_NEAR(r.T_map_base.translation().z(), truth.translation().z(), 3e-3);
  // The scan alone knows the axis orders of magnitude worse than across it.
  EXPECT_GT(r.translation_sigma_m, 20.0 * r.translation_sigma_min_m);
}

TEST(Corridor, AWellConstrainedRoomIsNotDegenerate) {
  FeatureMap map;
  const testing::FeatureScene room = testing::make_room_with_box(0.1, 0.0);
  map.insert(FeatureKind::kPlanar, room.planars_map);
  map.insert(FeatureKind::kEdge, room.edges_map);
  const Pose3d truth = Pose3d::from_xyz_rpy({0.5, 0.5, 1.3}, 0.0, 0.0, 0.4);
  const testing::FeatureScene scan = testing::observe(testing::make_room_with_box(0.1, 0.5), truth, 30.0, 0.01, 3, 2);
  ScanToMapRegistration reg;
  const RegistrationResult r = reg.align(map, scan.edges_map, scan.planars_map, truth);
  EXPECT_FALSE(r.degenerate);
  EXPECT_EQ(r.degenerate_directions, 0);
  // Margin to the threshold: the weakest direction of a room is many times above it (README).
  EXPECT_GT(r.eigenvalues(0), 4.0 * reg.params().degeneracy_eigenvalue);
}

}  // namespace
}  // namespace armap::registration
