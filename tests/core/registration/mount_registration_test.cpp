// The mount registration on synthetic rooms: a lidar's features seen from several known base poses
// through a wrong mount are registered against the map; the correction must be the mount error.
#include "armap/registration/mount_registration.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "synthetic_scene.hpp"

namespace armap::registration {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Observations of `scene` from `poses` by a lidar whose true mount is error * mount; the features
// are expressed in base through the nominal `mount`, as the odometry hands them over.
std::vector<MountObservation> observe_through(const testing::FeatureScene& scene, const std::vector<Pose3d>& poses,
                                              const Pose3d& error, double noise_m) {
  std::vector<MountObservation> out;
  std::uint32_t seed = 1;
  for (const Pose3d& T : poses) {
    // Features of the true lidar pose (T * error, the mount's own part cancels), then moved into
    // base by the nominal mount: base_nominal = error^-1 * base_true.
    const testing::FeatureScene seen = testing::observe(scene, T * error, 12.0, noise_m, 2, seed++);
    MountObservation o;
    o.T_map_base = T;
    for (const auto& p : seen.planars_map) o.planars_base.push_back(p);
    for (const auto& p : seen.edges_map) o.edges_base.push_back(p);
    out.push_back(std::move(o));
  }
  return out;
}

std::vector<Pose3d> walk() {
  std::vector<Pose3d> poses;
  for (int i = 0; i < 12; ++i) {
    poses.push_back(Pose3d::from_xyz_rpy({-3.0 + 0.5 * i, 0.3 * std::sin(i), 1.3}, 0.01 * std::cos(i),
                                         0.01 * std::sin(2 * i), 0.3 * i));
  }
  return poses;
}

TEST(MountRegistration, RecoversAMountErrorFromSweepsAtManyPoses) {
  const testing::FeatureScene room = testing::make_room_with_box(0.1, 0.0);
  FeatureMap map;
  map.insert(FeatureKind::kPlanar, room.planars_map);
  map.insert(FeatureKind::kEdge, room.edges_map);
  const Pose3d error = Pose3d::from_xyz_rpy({0.008, -0.006, 0.005}, 0.3 * kDeg, -0.25 * kDeg, 0.35 * kDeg);
  const auto obs = observe_through(testing::make_room_with_box(0.1, 0.5), walk(), error, 0.005);
  const MountRegistrationResult r = register_mount(map, obs, Pose3d::identity(), RegistrationParams{}, 30);
  ASSERT_TRUE(r.converged);
  EXPECT_EQ(r.degenerate_directions, 0);
  const Pose3d residual = r.correction * error.inverse();
  // 5 mm noise, a map on a 10 cm grid offset from the scan's by half a spacing: the room tests'
  // accuracy class (README), far below the error.
  EXPECT_LT(residual.translation().norm(), 1.0e-3) << residual.translation().transpose();
  EXPECT_LT(so3_log(residual.rotation()).norm(), 0.02 * kDeg);
}

TEST(MountRegistration, HoldsTheCorridorAxisItCannotSee) {
  const testing::FeatureScene corridor = testing::make_corridor(60.0, 0.1, 0.0);
  FeatureMap map;
  map.insert(FeatureKind::kPlanar, corridor.planars_map);
  std::vector<Pose3d> poses;
  // Walked straight (no yaw): the base x axis stays the corridor axis in every sweep.
  for (int i = 0; i < 10; ++i) poses.push_back(Pose3d::from_xyz_rpy({0.6 * i, 0.1 * std::sin(i), 1.2 + 0.05 * std::cos(i)}, 0.0, 0.0, 0.0));
  const Pose3d error = Pose3d::from_xyz_rpy({0.010, -0.006, 0.005}, 0.2 * kDeg, -0.2 * kDeg, 0.2 * kDeg);
  const auto obs = observe_through(testing::make_corridor(60.0, 0.1, 0.5), poses, error, 0.0);
  const MountRegistrationResult r = register_mount(map, obs, Pose3d::identity(), RegistrationParams{}, 30);
  EXPECT_GE(r.degenerate_directions, 1) << r.eigenvalues.transpose();
  // The axis stays where it was (no information), the observed directions are recovered.
  EXPECT_NEAR(r.correction.translation().x(), 0.0, 1e-3);
  EXPECT_NEAR(r.correction.translation().y(), error.translation().y(), 1e-3);
  EXPECT_NEAR(r.correction.translation().z(), error.translation().z(), 1e-3);
}

TEST(MountRegistration, NothingToMatchKeepsTheInitialCorrection) {
  const FeatureMap empty;
  const MountRegistrationResult r = register_mount(empty, {}, Pose3d::identity(), RegistrationParams{}, 30);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.correction.translation(), Eigen::Vector3d::Zero());
}

}  // namespace
}  // namespace armap::registration
