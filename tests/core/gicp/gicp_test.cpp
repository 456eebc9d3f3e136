#include "armap/gicp/gicp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <vector>

#include <Eigen/Eigenvalues>

#include "synthetic_scene.hpp"

namespace armap::gicp {
namespace {

using registration::testing::FeatureScene;

constexpr double kDeg = std::numbers::pi / 180.0;

std::vector<Eigen::Vector3f> all_points(const FeatureScene& s) {
  std::vector<Eigen::Vector3f> pts = s.planars_map;
  pts.insert(pts.end(), s.edges_map.begin(), s.edges_map.end());
  return pts;
}

double translation_error_m(const Pose3d& a, const Pose3d& b) { return (a.translation() - b.translation()).norm(); }
double rotation_error_deg(const Pose3d& a, const Pose3d& b) {
  return rotation_angle_between(a.rotation(), b.rotation()) / kDeg;
}

// The perturbation for loop candidates: 0.5 m and 10 degrees, on axes mixing all three.
Pose3d perturbed(const Pose3d& truth, double shift_m = 0.5, double angle_deg = 10.0) {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.5, 1.0).normalized();
  const Eigen::Vector3d shift = shift_m * Eigen::Vector3d(1.0, 1.0, -0.5).normalized();
  return Pose3d(so3_exp(angle_deg * kDeg * axis) * truth.rotation(), truth.translation() + shift);
}

// Converged to within max_m and max_deg of the truth.
void expect_recovered(const GicpResult& r, const Pose3d& truth, double max_m, double max_deg) {
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.status, GicpStatus::kConverged);
  EXPECT_LT(translation_error_m(r.T_target_source, truth), max_m);
  EXPECT_LT(rotation_error_deg(r.T_target_source, truth), max_deg);
}

bool all_finite(const GicpResult& r) {
  return pose_finite(r.T_target_source) && std::isfinite(r.inlier_ratio) && std::isfinite(r.inlier_rmse_m) &&
         std::isfinite(r.target_overlap) && std::isfinite(r.fitness_sum_m2) && std::isfinite(r.fitness_mean_m2) &&
         std::isfinite(r.cost) && r.information.allFinite() && r.information_eigenvalues.allFinite() &&
         std::isfinite(r.min_eigenvalue);
}

bool bit_identical(const GicpResult& a, const GicpResult& b) {
  const auto same = [](const auto& x, const auto& y) { return std::memcmp(&x, &y, sizeof(x)) == 0; };
  return same(a.T_target_source.rotation().coeffs(), b.T_target_source.rotation().coeffs()) &&
         same(a.T_target_source.translation(), b.T_target_source.translation()) && a.iterations == b.iterations &&
         a.correspondences == b.correspondences && a.inliers == b.inliers && same(a.fitness_sum_m2, b.fitness_sum_m2) &&
         same(a.cost, b.cost) && same(a.information, b.information) && same(a.target_overlap, b.target_overlap);
}

// Target: the room with a box and a pillar (tests/core/registration), surfaces every 5 cm, in the
// room's frame. Source: the same surfaces sampled half a spacing off, within 30 m of a sensor pose,
// in the sensor's frame. T_target_source = truth. Both voxelised at 0.1 m.
class Room : public ::testing::Test {
 protected:
  FeatureScene target_scene = registration::testing::make_room_with_box(0.05, 0.0);
  FeatureScene source_scene = registration::testing::make_room_with_box(0.05, 0.5);
  Pose3d truth = Pose3d::from_xyz_rpy({1.0, 0.5, 1.2}, 0.02, -0.01, 0.3);
  PreparedCloud target = preprocess(all_points(target_scene));

  std::vector<Eigen::Vector3f> source_points(double noise_m, std::uint32_t seed = 7) const {
    return all_points(registration::testing::observe(source_scene, truth, 30.0, noise_m, 1, seed));
  }
};

// Noise on every source point (1 cm: the RS-16's range noise), and the error, inlier ratio and
// overlap the 0.5 m / 10 degree perturbation is recovered with; the estimate averages ~30k residuals.
struct NoiseCase {
  double noise_m, max_error_m, max_error_deg, min_inlier_ratio;
};

class RoomWithNoise : public Room, public ::testing::WithParamInterface<NoiseCase> {};

TEST_P(RoomWithNoise, RecoversHalfAMetreAndTenDegrees) {
  const NoiseCase c = GetParam();
  const PreparedCloud source = preprocess(source_points(c.noise_m));
  Gicp gicp;
  const GicpResult r = gicp.align(target, source, perturbed(truth));
  expect_recovered(r, truth, c.max_error_m, c.max_error_deg);
  EXPECT_GT(r.inlier_ratio, c.min_inlier_ratio);
  EXPECT_GT(r.target_overlap, c.min_inlier_ratio);
  EXPECT_EQ(r.correspondences, r.source_points);
  EXPECT_LT(r.inlier_rmse_m, 0.05);
  EXPECT_LT(r.fitness_mean_m2, 0.01);
  EXPECT_TRUE(all_finite(r));
}

INSTANTIATE_TEST_SUITE_P(Gicp, RoomWithNoise,
                         ::testing::Values(NoiseCase{0.0, 1e-3, 0.01, 0.99}, NoiseCase{0.01, 3e-3, 0.03, 0.95}));

TEST_F(Room, ARobustKernelKeepsThirtyPercentOutliersOut) {
  auto pts = source_points(0.01);
  registration::testing::add_outliers(pts, 0.3, 8.0, 11);
  const PreparedCloud source = preprocess(pts);
  GicpParams params;
  params.kernel = registration::RobustKernel::kCauchy;
  Gicp gicp(params);
  const GicpResult r = gicp.align(target, source, perturbed(truth, 0.3, 5.0));
  expect_recovered(r, truth, 5e-3, 0.05);
  // The outliers are counted: fewer inliers than the clean scan's.
  EXPECT_LT(r.inlier_ratio, 0.9);
}

// The signals of a pose 0.5 m / 5 degrees off against those of the truth: what a verification reads.
TEST_F(Room, AMisalignedPoseShowsInItsSignals) {
  const PreparedCloud source = preprocess(source_points(0.01));
  Gicp gicp;
  const GicpResult good = gicp.evaluate(target, source, truth);
  const GicpResult bad = gicp.evaluate(target, source, perturbed(truth, 0.5, 5.0));
  EXPECT_EQ(good.status, GicpStatus::kEvaluated);
  EXPECT_EQ(good.iterations, 0);
  EXPECT_GT(good.inlier_ratio, 0.95);
  EXPECT_LT(bad.inlier_ratio, 0.6);
  EXPECT_LT(bad.target_overlap, 0.6);
  EXPECT_GT(bad.fitness_mean_m2, 5.0 * good.fitness_mean_m2);
  EXPECT_GT(bad.cost, 10.0 * good.cost);
  // fitness: the sum and mean of squared distances within 0.5 m, consistent with each other.
  EXPECT_NEAR(good.fitness_mean_m2 * good.fitness_count, good.fitness_sum_m2, 1e-9);
  EXPECT_LE(good.fitness_count, good.correspondences);
  EXPECT_LE(good.inliers, good.fitness_count);
}

TEST_F(Room, ANonOverlappingPairHasALowInlierRatio) {
  // A corridor (2 m wide, 2.5 m high) placed inside the room: floors coincide, nothing else does.
  const PreparedCloud corridor = preprocess(all_points(registration::testing::make_corridor(10.0, 0.05, 0.5)));
  Gicp gicp;
  const GicpResult r = gicp.align(target, corridor, Pose3d::identity());
  EXPECT_LT(r.inlier_ratio, 0.5);
  EXPECT_LT(r.target_overlap, 0.25);
  EXPECT_TRUE(all_finite(r));
  // Far apart: nothing within reach, no step.
  const GicpResult far = gicp.align(target, corridor, Pose3d::from_xyz_rpy({40.0, 0.0, 0.0}, 0, 0, 0));
  EXPECT_EQ(far.status, GicpStatus::kTooFewCorrespondences);
  EXPECT_FALSE(far.converged);
  EXPECT_EQ(far.correspondences, 0);
  EXPECT_EQ(far.inlier_ratio, 0.0);
  EXPECT_TRUE(all_finite(far));
}

// In a bare corridor the axis is unobservable: the information's smallest eigenvalue says so and
// its eigenvector is the translation along x (in source axes, which are the corridor's here). With
// covariances (eps, 1, 1) no direction is weightless: a correspondence between parallel planes
// weighs 1 / (1 + 1) along them and 1 / (2 eps) = 500 across, so the axis reads ~0.5 per correspondence.
TEST(Information, TheCorridorAxisIsTheWeakDirection) {
  const PreparedCloud target = preprocess(all_points(registration::testing::make_corridor(20.0, 0.05, 0.0)));
  const PreparedCloud source = preprocess(all_points(registration::testing::make_corridor(20.0, 0.05, 0.5)));
  Gicp gicp;
  const GicpResult r = gicp.evaluate(target, source, Pose3d::identity());
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(r.information);
  EXPECT_EQ(r.min_eigenvalue, r.information_eigenvalues(0));
  EXPECT_LT(r.min_eigenvalue, 0.6 * r.correspondences);
  EXPECT_LT(r.min_eigenvalue, 0.02 * r.information_eigenvalues(1));
  EXPECT_GT(std::abs(eig.eigenvectors()(3, 0)), 0.99);  // translation x
  // The room's weakest direction is far better constrained.
  const PreparedCloud room_t = preprocess(all_points(registration::testing::make_room_with_box(0.05, 0.0)));
  const PreparedCloud room_s = preprocess(all_points(registration::testing::make_room_with_box(0.05, 0.5)));
  const GicpResult room = gicp.evaluate(room_t, room_s, Pose3d::identity());
  EXPECT_GT(room.min_eigenvalue, 20.0 * room.correspondences);
  EXPECT_GT(room.min_eigenvalue, 100.0 * r.min_eigenvalue);
  EXPECT_TRUE(room.information.isApprox(room.information.transpose()));
}

// The information is J^T W J in the documented perturbation T <- T * (so3_exp(w), v): along any xi
// the cost's symmetric second difference is 2 xi^T I xi (no kernel: cost = sum e^T M e; the linear
// term cancels). The source is the target's own points seen from the truth (no voxelisation), so
// at the truth every nearest point is unique (the next is 10 cm away) and steps of 1e-5 change none.
TEST(Information, IsTheCostsCurvatureInSourceAxes) {
  const FeatureScene room = registration::testing::make_room_with_box(0.1, 0.0);
  const Pose3d truth = Pose3d::from_xyz_rpy({1.0, 0.5, 1.2}, 0.02, -0.01, 0.3);
  PreprocessParams raw;
  raw.voxel_size_m = 0.0;
  const PreparedCloud target = preprocess(all_points(room), raw);
  const PreparedCloud source = preprocess(all_points(registration::testing::observe(room, truth, 30.0, 0.0, 1, 1)), raw);
  GicpParams params;
  params.kernel.reset();
  Gicp gicp(params);
  const GicpResult r = gicp.evaluate(target, source, truth);
  EXPECT_EQ(r.correspondences, r.source_points);
  const auto cost = [&](const Vector6d& xi) {
    return gicp.evaluate(target, source, truth * Pose3d(so3_exp(xi.head<3>()), xi.tail<3>())).cost;
  };
  std::vector<Vector6d> directions;
  for (int i = 0; i < 6; ++i) directions.push_back(Vector6d::Unit(i));
  directions.push_back((Vector6d() << 0.3, -0.5, 1.0, 0.7, 0.2, -0.4).finished().normalized());
  for (const Vector6d& d : directions) {
    const Vector6d xi = 1e-5 * d;
    const double second = cost(xi) + cost(-xi) - 2.0 * r.cost;
    EXPECT_NEAR(second, 2.0 * xi.dot(r.information * xi), 1e-3 * second) << d.transpose();
  }
  // The target-axes reading of the same matrix is a different one: the convention matters.
  Matrix6d B = Matrix6d::Zero();
  B.topLeftCorner<3, 3>() = B.bottomRightCorner<3, 3>() = truth.rotation_matrix();
  EXPECT_FALSE((B * r.information * B.transpose()).isApprox(r.information, 1e-2));
}

TEST_F(Room, TheSameInputGivesBitIdenticalResults) {
  auto pts = source_points(0.01);
  const PreparedCloud source = preprocess(pts);
  Gicp a;
  const GicpResult first = a.align(target, source, perturbed(truth));
  const GicpResult again = a.align(target, source, perturbed(truth));  // reused instance
  const GicpResult other = Gicp().align(preprocess(all_points(target_scene)), preprocess(pts), perturbed(truth));
  // Bad points anywhere in the input are ignored without changing a bit.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  pts.insert(pts.begin() + 100, Eigen::Vector3f(nan, 0.0f, 0.0f));
  pts.insert(pts.begin() + 2000, Eigen::Vector3f(0.0f, std::numeric_limits<float>::infinity(), 0.0f));
  pts.emplace_back(3.0e6f, 0.0f, 0.0f);
  const GicpResult dirty = a.align(target, preprocess(pts), perturbed(truth));
  EXPECT_TRUE(bit_identical(first, again));
  EXPECT_TRUE(bit_identical(first, other));
  EXPECT_TRUE(bit_identical(first, dirty));
}

TEST_F(Room, EmptyOrTooSmallCloudsAreNotConvergedWithFiniteFields) {
  Gicp gicp;
  const PreparedCloud empty = preprocess(std::vector<Eigen::Vector3f>{});
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const PreparedCloud all_bad = preprocess(std::vector<Eigen::Vector3f>(100, Eigen::Vector3f(nan, nan, nan)));
  auto few_points = source_points(0.0);
  few_points.resize(15);  // a strip of floor: a handful of voxels
  PreprocessParams loose;
  loose.covariance.neighbours = 3;
  const PreparedCloud few = preprocess(few_points, loose);
  ASSERT_LT(few.size(), 20u);
  const Pose3d initial = perturbed(truth);
  for (const PreparedCloud* s : {&empty, &all_bad, &few}) {
    for (const bool as_target : {false, true}) {
      const GicpResult r = as_target ? gicp.align(*s, target, initial) : gicp.align(target, *s, initial);
      EXPECT_EQ(r.status, GicpStatus::kTooFewPoints);
      EXPECT_FALSE(r.converged);
      EXPECT_EQ(r.iterations, 0);
      EXPECT_TRUE(all_finite(r));
      EXPECT_EQ(r.T_target_source.translation(), initial.translation());
    }
  }
  EXPECT_EQ(gicp.align(empty, empty, initial).inlier_ratio, 0.0);
}

TEST(GicpParams, InvalidParametersAndPosesThrow) {
  const auto bad = [](auto&& edit) {
    GicpParams p;
    edit(p);
    EXPECT_THROW(Gicp{p}, std::invalid_argument);
  };
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  bad([](GicpParams& p) { p.max_correspondence_distance_m = 0.0; });
  bad([&](GicpParams& p) { p.max_correspondence_distance_m = inf; });
  bad([](GicpParams& p) { p.max_iterations = 0; });
  bad([&](GicpParams& p) { p.converged_rotation_rad = nan; });
  bad([](GicpParams& p) { p.converged_translation_m = -1.0; });
  bad([](GicpParams& p) { p.robust_scale_m = 0.0; });
  bad([](GicpParams& p) { p.robust_scale_anneal = 1.0; });
  bad([](GicpParams& p) { p.robust_scale_anneal = -0.1; });
  bad([](GicpParams& p) { p.coarse_stride = 0; });
  bad([](GicpParams& p) { p.min_correspondences = 5; });
  bad([&](GicpParams& p) { p.inlier_distance_m = nan; });
  bad([](GicpParams& p) { p.fitness_distance_m = -0.5; });
  bad([](GicpParams& p) { p.lm_initial_lambda = -1.0; });
  bad([](GicpParams& p) { p.lm_max_tries = 0; });
  Gicp gicp;
  const PreparedCloud empty;
  const Pose3d nan_pose(Eigen::Quaterniond::Identity(), Eigen::Vector3d(nan, 0.0, 0.0));
  EXPECT_THROW(gicp.align(empty, empty, nan_pose), std::invalid_argument);
  EXPECT_THROW(gicp.evaluate(empty, empty, nan_pose), std::invalid_argument);
}

}  // namespace
}  // namespace armap::gicp
