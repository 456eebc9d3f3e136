// Every verdict of the loop verifier fires on a cloud made for it, and a good loop is accepted with
// the truth's pose and an information matrix.
#include "armap/loop/verifier.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <numbers>

#include <Eigen/Eigenvalues>
#include <stdexcept>

#include "loop_test_scenes.hpp"

namespace armap::loop {
namespace {

using namespace armap::loop::testing;
constexpr double kDeg = std::numbers::pi / 180.0;

// The room with a box and a pillar: older submap at the room's origin, newer observed from `truth`.
class RoomLoop : public ::testing::Test {
 protected:
  Pose3d truth = Pose3d::from_xyz_rpy({1.0, 0.5, 1.2}, 0.02, -0.01, 0.3);
  gicp::PreparedCloud older = gicp::preprocess(all_points(registration::testing::make_room_with_box(0.05, 0.0)));
  gicp::PreparedCloud newer_cloud(double noise_m) const {
    return gicp::preprocess(all_points(
        registration::testing::observe(registration::testing::make_room_with_box(0.05, 0.5), truth, 30.0, noise_m, 1, 7)));
  }
  // The odometry has drifted 4 cm and 0.5 deg over the 40 m walked between the two.
  LoopCandidate candidate() const {
    const Pose3d drift = Pose3d::from_xyz_rpy({0.03, -0.02, 0.015}, 0.0, 0.0, 0.5 * kDeg);
    return odometry_candidate(submap_at(0, Pose3d::identity(), 0.0), submap_at(12, truth * drift, 40.0));
  }
};

TEST_F(RoomLoop, AGoodLoopIsAcceptedAtTheTruthWithItsInformation) {
  VerifierParams params;
  params.information_scale = 0.01;
  LoopVerifier verifier(params);
  const LoopResult r = verifier.verify(older, newer_cloud(0.01), candidate());
  EXPECT_EQ(r.verdict, Verdict::kAccepted) << verdict_name(r.verdict);
  EXPECT_LT((r.T_older_newer.translation() - truth.translation()).norm(), 0.005);
  EXPECT_LT(rotation_angle_between(r.T_older_newer.rotation(), truth.rotation()), 0.05 * kDeg);
  EXPECT_GT(r.signals.inlier_ratio, 0.8);
  EXPECT_GT(r.signals.target_overlap, 0.5);
  EXPECT_TRUE(r.signals.paper_test_passes);
  EXPECT_TRUE(r.signals.ambiguity.tested);
  EXPECT_EQ(r.signals.ambiguity.starts, 6);
  EXPECT_FALSE(r.signals.ambiguity.ambiguous);
  // The correction is the odometry's drift, within the bound for 40 m.
  EXPECT_NEAR(r.signals.odometry_correction.translation_m, 0.039, 0.01);
  const DriftModel drift;
  EXPECT_NEAR(r.signals.odometry_bound.translation_m, drift.translation_floor_m + drift.translation_per_m * 40.0, 1e-9);
  // information = scale * GICP's J^T W J: symmetric positive definite.
  EXPECT_TRUE(r.information.isApprox(r.information.transpose()));
  const Eigen::SelfAdjointEigenSolver<gicp::Matrix6d> es(r.information);
  EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
  EXPECT_NEAR(es.eigenvalues().minCoeff(), 0.01 * r.signals.min_eigenvalue, 1e-6 * r.signals.min_eigenvalue);
}

TEST_F(RoomLoop, TooFewPointsIsARegistrationFailure) {
  LoopVerifier verifier;
  std::vector<Eigen::Vector3f> few(older.points.begin(), older.points.begin() + 10);
  gicp::PreprocessParams as_is;
  as_is.voxel_size_m = 0.0;
  const LoopResult r = verifier.verify(older, gicp::preprocess(few, as_is), candidate());
  EXPECT_EQ(r.verdict, Verdict::kRegistrationFailed);
  EXPECT_TRUE(r.information.isZero());
}

TEST_F(RoomLoop, APartialViewIsLowOverlap) {
  // The newer submap saw only the room's east end: every newer point is on the older's surfaces,
  // but most of the older room has no counterpart (a far pass sharing part of the view).
  std::vector<Eigen::Vector3f> part;
  const auto full = all_points(registration::testing::make_room_with_box(0.05, 0.5));
  for (const auto& p : full)
    if (p.x() > 4.5f) part.push_back(p);
  LoopVerifier verifier;
  const LoopResult r = verifier.verify(older, gicp::preprocess(observe(part, truth, 30.0)), candidate());
  EXPECT_EQ(r.verdict, Verdict::kLowOverlap) << verdict_name(r.verdict);
  EXPECT_GT(r.signals.inlier_ratio, 0.8);
  EXPECT_LT(r.signals.target_overlap, 0.5);
}

TEST_F(RoomLoop, ThickSurfacesAreHighRmse) {
  // 4 cm noise: surfaces a few centimetres thick, as when a submap's sweeps disagree. A verifier
  // that asks for 3 cm (the default is 5 cm, README "Signals") rejects them; the walls still overlap.
  VerifierParams params;
  params.max_plane_rmse_m = 0.03;
  LoopVerifier verifier(params);
  const LoopResult r = verifier.verify(older, newer_cloud(0.04), candidate());
  EXPECT_EQ(r.verdict, Verdict::kHighRmse) << verdict_name(r.verdict) << " rmse " << r.signals.surface.plane_rmse_m;
  EXPECT_GT(r.signals.surface.plane_rmse_m, 0.03);
  EXPECT_GT(r.signals.surface.wall_overlap(), 0.5);
  // 1 cm noise: 1 cm across the surfaces, although the nearest voxel centre is 4 cm away on average.
  const LoopResult sharp = verifier.verify(older, newer_cloud(0.01), candidate());
  EXPECT_LT(sharp.signals.surface.plane_rmse_m, 0.012);
  EXPECT_GT(sharp.signals.inlier_rmse_m, 0.03);
}

TEST_F(RoomLoop, ASubmapInTheWrongPlaceOfTheRoomIsLowWallOverlap) {
  // The newer submap placed 2 m off, upside up: floor and ceiling still coincide (GICP's inlier
  // ratio stays high), the walls do not. The registration is held there (one iteration).
  VerifierParams params;
  params.gicp.max_iterations = 1;
  params.gicp.converged_translation_m = 10.0;  // "converged" after the one step
  params.gicp.converged_rotation_rad = 10.0;
  params.gicp.robust_scale_anneal = 0.0;
  LoopVerifier verifier(params);
  LoopCandidate c = candidate();
  c.T_older_newer_initial = Pose3d(truth.rotation(), truth.translation() + Eigen::Vector3d(2.0, 0.0, 0.0));
  const LoopResult r = verifier.verify(older, newer_cloud(0.01), c);
  EXPECT_EQ(r.verdict, Verdict::kLowWallOverlap) << verdict_name(r.verdict) << " inl " << r.signals.inlier_ratio
                                                 << " wall " << r.signals.surface.wall_overlap();
  EXPECT_LT(r.signals.surface.wall_overlap(), 0.5);
}

TEST(Corridor, ABareCorridorIsAWeakConstraint) {
  // Its axis is unobservable: GICP can put the newer submap anywhere along it.
  const Pose3d truth = Pose3d::from_xyz_rpy({2.0, 0.1, 1.2}, 0.0, 0.0, 0.05);
  const gicp::PreparedCloud older =
      gicp::preprocess(all_points(registration::testing::make_corridor(40.0, 0.05, 0.0)));
  const gicp::PreparedCloud newer = gicp::preprocess(all_points(
      registration::testing::observe(registration::testing::make_corridor(40.0, 0.05, 0.5), truth, 30.0, 0.005, 1, 3)));
  LoopVerifier verifier;
  const LoopResult r = verifier.verify(
      older, newer, odometry_candidate(submap_at(0, Pose3d::identity(), 0.0), submap_at(9, truth, 30.0)));
  EXPECT_EQ(r.verdict, Verdict::kWeakConstraint) << verdict_name(r.verdict);
  EXPECT_LT(r.signals.min_eigenvalue_per_correspondence, 1.0);
}

TEST_F(RoomLoop, APlaceTheOdometryCannotHaveReachedIsOdometryInconsistent) {
  // A front end claims the newer submap is here (and it registers perfectly), but the odometry put
  // it 3 m away after only 10 m of walking: 0.3 m of drift at most.
  const submap::Submap o = submap_at(0, Pose3d::identity(), 0.0);
  const submap::Submap n = submap_at(4, Pose3d(truth.rotation(), truth.translation() + Eigen::Vector3d(3.0, 0, 0)), 10.0);
  LoopVerifier verifier;
  const LoopResult r = verifier.verify(older, newer_cloud(0.01), place_recognition_candidate(o, n, truth));
  EXPECT_EQ(r.verdict, Verdict::kOdometryInconsistent) << verdict_name(r.verdict);
  EXPECT_NEAR(r.signals.odometry_correction.translation_m, 3.0, 0.01);
  EXPECT_LT((r.T_older_newer.translation() - truth.translation()).norm(), 0.005);
  // Without the odometry check the same candidate is accepted: the geometry alone cannot tell.
  VerifierParams geometry_only;
  geometry_only.check_odometry = false;
  LoopVerifier v2(geometry_only);
  EXPECT_EQ(v2.verify(older, newer_cloud(0.01), place_recognition_candidate(o, n, truth)).verdict, Verdict::kAccepted);
}

TEST(PillarHall, RepeatingPillarsAreAmbiguous) {
  // Pillars every 1.5 m along both walls: the hall's axis is pinned down only modulo the pitch, so a
  // start one pitch off converges one pitch off with as many inliers.
  const double pitch = 1.5;
  const Pose3d truth = Pose3d::from_xyz_rpy({0.3, 0.2, 1.3}, 0.0, 0.0, 0.1);
  const gicp::PreparedCloud older = gicp::preprocess(make_pillar_hall(60.0, pitch, 0.05, 0.0));
  const gicp::PreparedCloud newer = gicp::preprocess(observe(make_pillar_hall(60.0, pitch, 0.05, 0.5), truth, 20.0));
  VerifierParams params;
  params.ambiguity.shift_m = pitch;
  LoopVerifier verifier(params);
  // 200 m walked: the odometry may have drifted 2.1 m, more than a pitch, so it cannot tell.
  const LoopResult r = verifier.verify(
      older, newer, odometry_candidate(submap_at(0, Pose3d::identity(), 0.0), submap_at(9, truth, 200.0)));
  EXPECT_EQ(r.verdict, Verdict::kAmbiguous) << verdict_name(r.verdict) << " eig/corr "
                                            << r.signals.min_eigenvalue_per_correspondence;
  EXPECT_GE(r.signals.ambiguity.distinct, 1);
  EXPECT_GE(r.signals.ambiguity.best_alternative_inlier_share, 0.9);
  EXPECT_NEAR(r.signals.ambiguity.best_alternative_translation_m, pitch, 0.1);
  // After 30 m the odometry is good to 0.4 m: a pitch away is ruled out, the restarts stay within
  // the bound, and the loop is accepted.
  const LoopResult short_walk = verifier.verify(
      older, newer, odometry_candidate(submap_at(0, Pose3d::identity(), 0.0), submap_at(9, truth, 30.0)));
  EXPECT_EQ(short_walk.verdict, Verdict::kAccepted) << verdict_name(short_walk.verdict);
}

TEST(WeakDirections, AreTheMarginalTranslationInformationsEigenvectors) {
  gicp::Matrix6d H = gicp::Matrix6d::Identity() * 100.0;
  H(3, 3) = 1.0;   // x translation weakest
  H(5, 5) = 10.0;  // then z
  const Eigen::Matrix3d weak = weak_translation_directions(H);
  EXPECT_NEAR(std::abs(weak.col(0).x()), 1.0, 1e-9);
  EXPECT_NEAR(std::abs(weak.col(1).z()), 1.0, 1e-9);
}

TEST(Verifier, InvalidParametersAndCandidatesThrow) {
  VerifierParams p;
  p.min_inlier_ratio = 1.5;
  EXPECT_THROW(LoopVerifier{p}, std::invalid_argument);
  p = {};
  p.max_plane_rmse_m = 0;
  EXPECT_THROW(LoopVerifier{p}, std::invalid_argument);
  p = {};
  p.drift.translation_per_m = -1;
  EXPECT_THROW(LoopVerifier{p}, std::invalid_argument);
  p = {};
  p.ambiguity.min_inlier_share = 0;
  EXPECT_THROW(LoopVerifier{p}, std::invalid_argument);
  p = {};
  p.information_scale = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(LoopVerifier{p}, std::invalid_argument);
  EXPECT_THROW(odometry_candidate(submap_at(3, {}, 10.0), submap_at(2, {}, 20.0)), std::invalid_argument);
  EXPECT_THROW(odometry_candidate(submap_at(1, {}, 10.0), submap_at(2, {}, 5.0)), std::invalid_argument);
  Pose3d bad(Eigen::Quaterniond::Identity(), Eigen::Vector3d(std::numeric_limits<double>::infinity(), 0, 0));
  EXPECT_THROW(place_recognition_candidate(submap_at(1, {}, 1.0), submap_at(2, {}, 5.0), bad), std::invalid_argument);
}

TEST(Verdicts, NamesRoundTrip) {
  for (const Verdict v : {Verdict::kAccepted, Verdict::kRegistrationFailed, Verdict::kLowOverlap,
                          Verdict::kLowWallOverlap, Verdict::kHighRmse,
                          Verdict::kWeakConstraint, Verdict::kOdometryInconsistent, Verdict::kAmbiguous,
                          Verdict::kPairwiseInconsistent})
    EXPECT_EQ(verdict_from_name(verdict_name(v)), v);
  EXPECT_FALSE(verdict_from_name("maybe").has_value());
}

}  // namespace
}  // namespace armap::loop
