// Drift and RPE: a 1 % scale error reads 1 %, a yaw-rate error reads its deg/m, results are
// unchanged by moving the estimate rigidly, and short paths give zero segments, not NaN.
#include "armap/eval/rpe.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "trajectory_fixtures.hpp"

namespace armap::eval {
namespace {

constexpr double kTol = 1e-9;  // double round-off on ~100 m paths, far below a real 1e-3 error

// Straight walk along a diagonal at 1.25 m/s with a wobbling orientation (the wobble must cancel
// out of the relative error when estimate and reference share it).
Pose3d straight(double t) {
  const Pose3d w = test::wobbly_walk(t);
  return {w.rotation(), Eigen::Vector3d(1.0, 0.75, 0.0) * t};
}

std::vector<PosePair> scaled_copy(const std::vector<StampedPose>& ref, double scale) {
  std::vector<PosePair> pairs;
  for (const auto& p : ref) {
    pairs.push_back({p.t_s, Pose3d(p.pose.rotation(), scale * p.pose.translation()), p.pose});
  }
  return pairs;
}

TEST(Drift, OnePercentScaleErrorIsOnePercentOnAStraightPath) {
  // 10 Hz and 1.25 m/s: 10 m is reached between samples, so the segment end overshoots the
  // nominal length; the percentage must not depend on it.
  const auto ref = test::sample(50.0, 80.0, 10.0, straight);
  const RpeResult r = compute_drift(scaled_copy(ref, 1.01), 10.0);
  EXPECT_EQ(r.segment_m, 10.0);
  // Segments start at every pose up to 10 m before the end (100 m path).
  EXPECT_EQ(r.segments, ref.size() - 80u);
  EXPECT_NEAR(r.translation_pct.min, 1.0, kTol);
  EXPECT_NEAR(r.translation_pct.max, 1.0, kTol);
  EXPECT_LT(r.rotation_deg_per_m.max, kTol);
}

TEST(Drift, ScaleErrorOnACurvedPathIsAtMostThePercentage) {
  // The error is 1 % of the chord, and a chord is never longer than its arc.
  const auto ref = test::sample(0.0, 120.0, 10.0, test::wobbly_walk);
  const RpeResult r = compute_drift(scaled_copy(ref, 1.01), 10.0);
  ASSERT_GT(r.segments, 0u);
  EXPECT_LE(r.translation_pct.max, 1.0 + kTol);
  EXPECT_GT(r.translation_pct.min, 0.0);
}

TEST(Drift, YawRateErrorGivesItsDegreesPerMetre) {
  // Reference: straight line at v = 0.8 m/s, fixed heading. Estimate: same positions, heading
  // drifting at 0.4 deg/s. Over a segment of duration dt the rotation error is 0.4 dt deg and the
  // path 0.8 dt m: 0.5 deg/m whatever dt is.
  const double v = 0.8;
  const double rate_rad_s = 0.4 * std::numbers::pi / 180.0;
  const auto ref = test::sample(0.0, 60.0, 20.0, [v](double t) {
    return Pose3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(v * t, 0.0, 0.0));
  });
  std::vector<PosePair> pairs;
  for (const auto& p : ref) {
    pairs.push_back({p.t_s, Pose3d(test::yaw(rate_rad_s * p.t_s), p.pose.translation()), p.pose});
  }
  const RpeResult r = compute_drift(pairs, 5.0);
  ASSERT_GT(r.segments, 0u);
  EXPECT_NEAR(r.rotation_deg_per_m.min, 0.5, kTol);
  EXPECT_NEAR(r.rotation_deg_per_m.max, 0.5, kTol);
  // evo-style RPE over 1 s: 0.4 deg each.
  const RpeDeltaResult d = compute_rpe_delta(pairs, 1.0);
  EXPECT_EQ(d.pairs, ref.size() - 20u);
  EXPECT_NEAR(d.rotation_deg.min, 0.4, 1e-7);
  EXPECT_NEAR(d.rotation_deg.max, 0.4, 1e-7);
}

TEST(Drift, IsInvariantToARigidMotionOfTheEstimate) {
  const auto ref = test::sample(0.0, 120.0, 10.0, test::wobbly_walk);
  auto pairs = scaled_copy(ref, 1.02);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    pairs[k].est = Pose3d(pairs[k].est.rotation() * test::yaw(0.01 * std::sin(0.3 * static_cast<double>(k))),
                          pairs[k].est.translation());
  }
  const RpeResult before = compute_drift(pairs, 10.0);
  std::mt19937 rng(5);
  const Pose3d T = test::random_pose(rng, 100.0);
  for (auto& p : pairs) p.est = T * p.est;
  const RpeResult after = compute_drift(pairs, 10.0);
  EXPECT_EQ(after.segments, before.segments);
  EXPECT_NEAR(after.translation_pct.rmse, before.translation_pct.rmse, 1e-9);
  EXPECT_NEAR(after.rotation_deg_per_m.rmse, before.rotation_deg_per_m.rmse, 1e-9);
}

TEST(Drift, HandComputedFourPoses) {
  // Reference along x: 0, 1, 2, 3 m. Estimate: 0, 1.1, 2.1, 3.3 m. Segments of 2 m:
  //   start 0 -> end 2 (ref 2 m, est 2.1 m): error 0.1 m = 5 %
  //   start 1 -> end 3 (ref 2 m, est 2.2 m): error 0.2 m = 10 %
  //   start 2: path ends 1 m later, no segment.
  // rmse = sqrt((25 + 100) / 2) = 7.9057 %, mean 7.5 %.
  std::vector<PosePair> pairs;
  const double ref_x[] = {0, 1, 2, 3};
  const double est_x[] = {0, 1.1, 2.1, 3.3};
  for (int k = 0; k < 4; ++k) {
    pairs.push_back({static_cast<double>(k), Pose3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(est_x[k], 0, 0)),
                     Pose3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(ref_x[k], 0, 0))});
  }
  const RpeResult r = compute_drift(pairs, 2.0);
  EXPECT_EQ(r.segments, 2u);
  EXPECT_NEAR(r.translation_pct.mean, 7.5, 1e-12);
  EXPECT_NEAR(r.translation_pct.rmse, 7.905694150420948, 1e-12);
  // RPE over one frame: 0.1, 0.0, 0.2 m.
  const RpeDeltaResult f = compute_rpe_delta_frames(pairs, 1);
  EXPECT_EQ(f.pairs, 3u);
  EXPECT_NEAR(f.translation_m.median, 0.1, 1e-12);
  EXPECT_NEAR(f.translation_m.max, 0.2, 1e-12);
  EXPECT_NEAR(f.translation_m.min, 0.0, 1e-12);
}

TEST(RpeDelta, HandComputedErrorIsExpressedInTheStartFrame) {
  // Reference: 1 m forward along x, no turn. Estimate A: the same 1 m but ending turned 90 deg:
  // E = (I, x 1)^-1 (Rz90, x 1) = (Rz90, 0), so no translation error and 90 deg rotation error.
  // Estimate B: starts turned 90 deg and walks 1 m along its own forward axis (world y): its
  // motion seen from its start is (I, x 1), identical to the reference, so no error at all.
  const Pose3d ref_i;
  const Pose3d ref_j(Eigen::Quaterniond::Identity(), Eigen::Vector3d(1, 0, 0));
  const std::vector<PosePair> a{{0.0, Pose3d(), ref_i},
                                {1.0, Pose3d(test::yaw(std::numbers::pi / 2), Eigen::Vector3d(1, 0, 0)), ref_j}};
  const RpeDeltaResult ra = compute_rpe_delta_frames(a, 1);
  EXPECT_NEAR(ra.translation_m.max, 0.0, 1e-12);
  EXPECT_NEAR(ra.rotation_deg.max, 90.0, 1e-9);
  const std::vector<PosePair> b{{0.0, Pose3d(test::yaw(std::numbers::pi / 2), Eigen::Vector3d::Zero()), ref_i},
                                {1.0, Pose3d(test::yaw(std::numbers::pi / 2), Eigen::Vector3d(0, 1, 0)), ref_j}};
  const RpeDeltaResult rb = compute_rpe_delta(b, 1.0);
  EXPECT_EQ(rb.pairs, 1u);
  EXPECT_NEAR(rb.translation_m.max, 0.0, 1e-12);
  EXPECT_NEAR(rb.rotation_deg.max, 0.0, 1e-9);
}

TEST(Drift, PathShorterThanTheSegmentGivesNoSegments) {
  const auto ref = test::sample(0.0, 5.0, 10.0, straight);  // 6.25 m
  const RpeResult r = compute_drift(scaled_copy(ref, 1.01), 10.0);
  EXPECT_EQ(r.segments, 0u);
  EXPECT_EQ(r.translation_pct.n, 0u);
  EXPECT_EQ(r.translation_pct.rmse, 0.0);
  EXPECT_EQ(compute_drift({}, 10.0).segments, 0u);
  EXPECT_THROW(compute_drift(scaled_copy(ref, 1.0), 0.0), EvalError);
  EXPECT_THROW(compute_drift(scaled_copy(ref, 1.0), std::nan("")), EvalError);
}

TEST(RpeDelta, SkipsIntervalsAcrossAHoleInTheEstimate) {
  auto ref = test::sample(0.0, 20.0, 10.0, straight);
  auto pairs = scaled_copy(ref, 1.01);
  // Remove 5 s of estimate: a start pose before the hole has its 1 s partner more than 2 s away.
  std::erase_if(pairs, [](const PosePair& p) { return p.t_s > 8.05 && p.t_s < 12.95; });
  const RpeDeltaResult d = compute_rpe_delta(pairs, 1.0);
  // Without the hole 191 intervals; starts in (7.05, 8.05] (10 poses) lose their partner.
  EXPECT_EQ(d.pairs, pairs.size() - 10u - 10u);
  // Each kept interval is 1 s = 1.25 m of path, 1 % of it wrong.
  EXPECT_NEAR(d.translation_m.max, 0.0125, 1e-9);
  EXPECT_THROW(compute_rpe_delta(pairs, 0.0), EvalError);
  EXPECT_THROW(compute_rpe_delta_frames(pairs, 0), EvalError);
}

TEST(PathLength, SumsTheSteps) {
  const std::vector<StampedPose> square{{0, Pose3d(Eigen::Quaterniond::Identity(), {0, 0, 0})},
                                        {1, Pose3d(Eigen::Quaterniond::Identity(), {3, 0, 0})},
                                        {2, Pose3d(Eigen::Quaterniond::Identity(), {3, 4, 0})},
                                        {3, Pose3d(Eigen::Quaterniond::Identity(), {0, 0, 0})}};
  EXPECT_NEAR(path_length_m(square), 12.0, 1e-12);
  EXPECT_EQ(path_length_m({}), 0.0);
  EXPECT_EQ(path_length_m(std::span(square).first(1)), 0.0);
}

}  // namespace
}  // namespace armap::eval
