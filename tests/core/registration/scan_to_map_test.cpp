#include "armap/registration/scan_to_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <functional>
#include <numbers>
#include <thread>
#include <vector>

#include "synthetic_scene.hpp"

namespace armap::registration {
namespace {

using testing::FeatureScene;

constexpr double kDeg = std::numbers::pi / 180.0;

FeatureMap map_of(const FeatureScene& scene) {
  FeatureMap map;
  map.insert(FeatureKind::kEdge, scene.edges_map);
  map.insert(FeatureKind::kPlanar, scene.planars_map);
  return map;
}

double translation_error_m(const Pose3d& a, const Pose3d& b) { return (a.translation() - b.translation()).norm(); }
double rotation_error_deg(const Pose3d& a, const Pose3d& b) {
  return rotation_angle_between(a.rotation(), b.rotation()) / kDeg;
}

bool all_finite(const RegistrationResult& r) {
  return r.T_map_base.rotation().coeffs().allFinite() && r.T_map_base.translation().allFinite() &&
         std::isfinite(r.edge_rms_m) && std::isfinite(r.planar_rms_m) && std::isfinite(r.inlier_fraction) &&
         r.eigenvalues.allFinite() && r.information.allFinite();
}

// The test perturbation: 0.3 m and 5 degrees, on an axis mixing all three.
Pose3d perturbed(const Pose3d& truth) {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.5, 1.0).normalized();
  const Eigen::Vector3d shift = 0.3 * Eigen::Vector3d(1.0, 1.0, -0.5).normalized();
  return Pose3d(so3_exp(5.0 * kDeg * axis) * truth.rotation(), truth.translation() + shift);
}

class RoomWithBox : public ::testing::Test {
 protected:
  // Map and scan sample the same surfaces at different places (grid phase 0 and 0.5), so no scan point
  // coincides with a map point.
  FeatureScene map_scene = testing::make_room_with_box(0.1, 0.0);
  FeatureScene scan_scene = testing::make_room_with_box(0.1, 0.5);
  FeatureMap map = map_of(map_scene);
  Pose3d truth = Pose3d::from_xyz_rpy({1.0, 0.5, 1.2}, 0.02, -0.01, 0.3);
  // Every 3rd scan feature: ~3,000 planar and ~100 edge features, the size of an RS-16 scan's selection.
  FeatureScene observe(double noise_m, std::uint32_t seed = 7) const {
    return testing::observe(scan_scene, truth, 30.0, noise_m, 3, seed);
  }
};

TEST_F(RoomWithBox, RecoversAPerturbationExactlyWithoutNoise) {
  const FeatureScene scan = observe(0.0);
  ScanToMapRegistration reg;
  const RegistrationResult r = reg.align(map, scan.edges_map, scan.planars_map, perturbed(truth));
  EXPECT_TRUE(r.converged);
  EXPECT_FALSE(r.degenerate);
  EXPECT_LT(translation_error_m(r.T_map_base, truth), 1e-3);
  EXPECT_LT(rotation_error_deg(r.T_map_base, truth), 0.01);
  EXPECT_GT(r.edge_matches, 0);
  EXPECT_GT(r.inlier_fraction, 0.8);
  EXPECT_TRUE(all_finite(r));
}

// The correspondence search split over threads (set_range_runner) gives the one-thread result bit
// for bit, whatever order and threads the pieces run on.
TEST_F(RoomWithBox, SearchOnThreadsGivesTheOneThreadResultExactly) {
  const FeatureScene scan = observe(0.01);
  ScanToMapRegistration serial;
  const RegistrationResult a = serial.align(map, scan.edges_map, scan.planars_map, perturbed(truth));
  ScanToMapRegistration threaded;
  std::size_t calls = 0;
  threaded.set_range_runner([&](std::size_t n, const std::function<void(std::size_t, std::size_t)>& f) {
    ++calls;
    // Backwards, the last piece on a thread of its own, the rest here.
    std::thread last([&] { f(n - 1, n); });
    for (std::size_t k = n - 1; k-- > 0;) f(k, k + 1);
    last.join();
  });
  const RegistrationResult b = threaded.align(map, scan.edges_map, scan.planars_map, perturbed(truth));
  EXPECT_GT(calls, 0u);
  // Exactly equal doubles (not memcmp: Pose3d has padding).
  EXPECT_TRUE(a.T_map_base.rotation().coeffs() == b.T_map_base.rotation().coeffs());
  EXPECT_TRUE(a.T_map_base.translation() == b.T_map_base.translation());
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.planar_matches, b.planar_matches);
  EXPECT_EQ(a.edge_matches, b.edge_matches);
  EXPECT_EQ(a.information, b.information);
}

// 1 cm noise on every scan feature: the estimate averages thousands of residuals, so its error is far
// below the noise; "a few mm" (issue) is asserted as 3 mm and 0.05 degrees.
TEST_F(RoomWithBox, RecoversAPerturbationWithinMillimetresWithCentimetreNoise) {
  const FeatureScene scan = observe(0.01);
  ScanToMapRegistration reg;
  const RegistrationResult r = reg.align(map, scan.edges_map, scan.planars_map, perturbed(truth));
  EXPECT_TRUE(r.converged);
  EXPECT_LT(translation_error_m(r.T_map_base, truth), 3e-3);
  EXPECT_LT(rotation_error_deg(r.T_map_base, truth), 0.05);
  // The inlier residual RMS is at least the noise projected on the normal (sigma = 1 cm, less the
  // ~10 % absorbed by the fitted plane); nearest-neighbour mismatches at the room's corners (a floor
  // point a few cm from a wall matched to the wall) add to it, by 2.4 mm as measured (README).
  EXPECT_GT(r.planar_rms_m, 0.008);
  EXPECT_LT(r.planar_rms_m, 0.02);
}

// 30 % of the features replaced by random points in the room's volume: the robust kernel keeps them
// from pulling the estimate, which stays within the 1 cm-noise accuracy bound.
TEST_F(RoomWithBox, ConvergesWithThirtyPercentOutliers) {
  FeatureScene scan = observe(0.01);
  testing::add_outliers(scan.planars_map, 0.3, 5.0, 11);
  testing::add_outliers(scan.edges_map, 0.3, 5.0, 12);
  ScanToMapRegistration reg;
  const RegistrationResult r = reg.align(map, scan.edges_map, scan.planars_map, perturbed(truth));
  EXPECT_TRUE(r.converged);
  EXPECT_LT(translation_error_m(r.T_map_base, truth), 5e-3);
  EXPECT_LT(rotation_error_deg(r.T_map_base, truth), 0.05);
  EXPECT_LT(r.inlier_fraction, 0.85);  // the outliers are seen as such
}

TEST_F(RoomWithBox, NonFiniteFeaturesAreIgnored) {
  const FeatureScene scan = observe(0.01);
  FeatureScene dirty = scan;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < dirty.planars_map.size(); i += 10) {
    dirty.planars_map.insert(dirty.planars_map.begin() + static_cast<std::ptrdiff_t>(i), Eigen::Vector3f(nan, 0, 0));
  }
  dirty.edges_map.push_back(Eigen::Vector3f(0, std::numeric_limits<float>::infinity(), 0));
  ScanToMapRegistration reg;
  const RegistrationResult clean_r = reg.align(map, scan.edges_map, scan.planars_map, perturbed(truth));
  const RegistrationResult dirty_r = reg.align(map, dirty.edges_map, dirty.planars_map, perturbed(truth));
  // Skipping a non-finite point leaves every sum in the same order: the results are bit-identical.
  EXPECT_EQ(dirty_r.T_map_base.translation(), clean_r.T_map_base.translation());
  EXPECT_EQ(dirty_r.T_map_base.rotation().coeffs(), clean_r.T_map_base.rotation().coeffs());
  EXPECT_EQ(dirty_r.inlier_fraction, clean_r.inlier_fraction);
  EXPECT_TRUE(all_finite(dirty_r));
}

TEST_F(RoomWithBox, IsDeterministic) {
  const FeatureScene scan = observe(0.01);
  ScanToMapRegistration reg_a, reg_b;
  const RegistrationResult a = reg_a.align(map, scan.edges_map, scan.planars_map, perturbed(truth));
  // A second instance, a reused instance after another call, and a map built again from the same input.
  const RegistrationResult b = reg_b.align(map, scan.edges_map, scan.planars_map, perturbed(truth));
  reg_a.align(map, scan.planars_map, scan.edges_map, truth);
  const FeatureMap map_again = map_of(map_scene);
  const RegistrationResult c = reg_a.align(map_again, scan.edges_map, scan.planars_map, perturbed(truth));
  for (const RegistrationResult* other : {&b, &c}) {
    EXPECT_EQ(
        std::memcmp(a.T_map_base.translation().data(), other->T_map_base.translation().data(), 3 * sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(a.T_map_base.rotation().coeffs().data(), other->T_map_base.rotation().coeffs().data(),
                          4 * sizeof(double)),
              0);
    EXPECT_EQ(std::memcmp(a.information.data(), other->information.data(), 36 * sizeof(double)), 0);
    EXPECT_EQ(a.iterations, other->iterations);
  }
}

TEST(ScanToMap, EmptyMapOrTooFewFeaturesIsNotConvergedAndKeepsThePrior) {
  const Pose3d prior = Pose3d::from_xyz_rpy({1, 2, 3}, 0.1, 0.2, 0.3);
  const FeatureScene room = testing::make_room_with_box(0.1);
  ScanToMapRegistration reg;
  const FeatureMap empty_map;
  const RegistrationResult r1 = reg.align(empty_map, room.edges_map, room.planars_map, prior);
  EXPECT_FALSE(r1.converged);
  EXPECT_TRUE(all_finite(r1));
  EXPECT_EQ(r1.T_map_base.translation(), prior.translation());

  const FeatureMap map = map_of(room);
  const std::vector<Eigen::Vector3f> few(room.planars_map.begin(), room.planars_map.begin() + 5);
  const RegistrationResult r2 = reg.align(map, {}, few, prior);
  EXPECT_FALSE(r2.converged);
  EXPECT_TRUE(all_finite(r2));
  EXPECT_EQ(r2.T_map_base.translation(), prior.translation());

  const RegistrationResult r3 = reg.align(map, {}, {}, prior);
  EXPECT_FALSE(r3.converged);
  EXPECT_TRUE(all_finite(r3));
}

TEST(ScanToMap, RejectsANonFinitePriorAndInvalidParameters) {
  const FeatureMap map = map_of(testing::make_room_with_box(0.2));
  ScanToMapRegistration reg;
  const Pose3d bad(Eigen::Quaterniond::Identity(), Eigen::Vector3d(std::nan(""), 0, 0));
  EXPECT_THROW(reg.align(map, {}, {}, bad), std::invalid_argument);
  RegistrationParams p;
  p.match.neighbours = 2;
  EXPECT_THROW(ScanToMapRegistration{p}, std::invalid_argument);
  p = {};
  p.robust_scale_m = 0.0;
  EXPECT_THROW(ScanToMapRegistration{p}, std::invalid_argument);
}

}  // namespace
}  // namespace armap::registration
