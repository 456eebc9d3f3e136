// ATE and its statistics: zero for a rigidly moved copy after SE(3) alignment, the known offset
// without alignment, a hand-computed case, and errors instead of NaN for degenerate input.
#include "armap/eval/ate.hpp"

#include <cmath>
#include <random>
#include <vector>

#include <limits>

#include <gtest/gtest.h>

#include "trajectory_fixtures.hpp"

namespace armap::eval {
namespace {

// Positions within ~10 m in double precision: 1e-9 m / 1e-7 deg are far above round-off and far
// below any real error.
constexpr double kPosTol = 1e-9;
constexpr double kDegTol = 1e-7;

std::vector<StampedPose> walk() { return test::sample(100.0, 60.0, 10.0, test::wobbly_walk); }

std::vector<StampedPose> moved(const std::vector<StampedPose>& poses, const Pose3d& T, double scale = 1.0) {
  std::vector<StampedPose> out;
  for (const auto& p : poses) {
    out.push_back({p.t_s, Pose3d(T.rotation() * p.pose.rotation(),
                                 scale * (T.rotation() * p.pose.translation()) + T.translation())});
  }
  return out;
}

TEST(ErrorStats, HandComputed) {
  // values 0.3, 0.4, 0.0: mean 0.7/3, rmse sqrt(0.25/3), median 0.3, population std
  // sqrt(0.25/3 - (0.7/3)^2) = sqrt(0.0288889).
  const ErrorStats s = error_stats({0.3, 0.4, 0.0});
  EXPECT_EQ(s.n, 3u);
  EXPECT_NEAR(s.mean, 0.2333333333333, 1e-12);
  EXPECT_NEAR(s.rmse, 0.2886751345948, 1e-12);
  EXPECT_NEAR(s.median, 0.3, 1e-15);
  EXPECT_NEAR(s.std_dev, 0.1699673171197, 1e-12);
  EXPECT_EQ(s.min, 0.0);
  EXPECT_EQ(s.max, 0.4);
  EXPECT_NEAR(error_stats({4.0, 1.0, 3.0, 2.0}).median, 2.5, 1e-15);  // even count: mean of the middle two
}

TEST(ErrorStats, EmptyIsZeroCountAndNonFiniteIsAnError) {
  const ErrorStats s = error_stats({});
  EXPECT_EQ(s.n, 0u);
  EXPECT_EQ(s.rmse, 0.0);
  EXPECT_THROW(error_stats({1.0, std::nan("")}), EvalError);
  EXPECT_THROW(error_stats({std::numeric_limits<double>::infinity()}), EvalError);
}

TEST(Ate, RigidlyMovedCopyIsZeroAfterSe3Alignment) {
  const auto ref = walk();
  for (unsigned seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE(seed);
    std::mt19937 rng(seed);
    const Pose3d T = test::random_pose(rng, 100.0);
    const auto pairs = test::zip(moved(ref, T), ref);
    const AteResult r = compute_ate(pairs, AlignMode::kSE3);
    EXPECT_EQ(r.pairs, ref.size());
    EXPECT_LT(r.translation_m.max, kPosTol);
    EXPECT_LT(r.rotation_deg.max, kDegTol);
    // The alignment is the inverse of the applied motion.
    EXPECT_LT(rotation_angle_between(r.alignment.T.rotation(), T.inverse().rotation()), 1e-9);
    EXPECT_LT((r.alignment.T.translation() - T.inverse().translation()).norm(), 1e-8);
  }
}

TEST(Ate, ScaledCopyIsZeroOnlyAfterSim3Alignment) {
  const auto ref = walk();
  std::mt19937 rng(11);
  const Pose3d T = test::random_pose(rng, 20.0);
  const auto pairs = test::zip(moved(ref, T, 1.07), ref);
  const AteResult sim = compute_ate(pairs, AlignMode::kSim3);
  EXPECT_LT(sim.translation_m.max, kPosTol);
  EXPECT_LT(sim.rotation_deg.max, kDegTol);
  EXPECT_NEAR(sim.alignment.scale, 1.0 / 1.07, 1e-12);
  // SE(3) cannot undo the 7 % scale: the walk spans ~16 m, so errors reach decimetres.
  EXPECT_GT(compute_ate(pairs, AlignMode::kSE3).translation_m.max, 0.1);
}

TEST(Ate, TranslatedCopyWithoutAlignmentHasTheOffsetAsError) {
  const auto ref = walk();
  const Eigen::Vector3d offset(0.3, -0.4, 0.12);
  const auto pairs = test::zip(moved(ref, Pose3d(Eigen::Quaterniond::Identity(), offset)), ref);
  const AteResult r = compute_ate(pairs, AlignMode::kNone);
  for (const double v :
       {r.translation_m.rmse, r.translation_m.mean, r.translation_m.median, r.translation_m.min, r.translation_m.max}) {
    EXPECT_NEAR(v, offset.norm(), 1e-12);
  }
  EXPECT_LT(r.translation_m.std_dev, 1e-9);
  EXPECT_LT(r.rotation_deg.max, kDegTol);
  EXPECT_EQ(r.alignment.scale, 1.0);
  EXPECT_EQ(r.alignment.T.translation(), Eigen::Vector3d::Zero());
  // SE(3) alignment removes a constant offset completely.
  EXPECT_LT(compute_ate(pairs, AlignMode::kSE3).translation_m.max, kPosTol);
}

TEST(Ate, ConstantYawOffsetWithoutAlignmentIsThatAngle) {
  const auto ref = walk();
  const auto pairs = test::zip(moved(ref, Pose3d(test::yaw(0.1), Eigen::Vector3d::Zero())), ref);
  const AteResult r = compute_ate(pairs, AlignMode::kNone);
  EXPECT_NEAR(r.rotation_deg.min, test::deg(0.1), kDegTol);
  EXPECT_NEAR(r.rotation_deg.max, test::deg(0.1), kDegTol);
}

TEST(Ate, HandComputedSquare) {
  // Reference: square corners (0,0) (2,0) (2,2) (0,2); estimate: the same square enlarged by 10 %
  // about its centre (1,1): (-0.1,-0.1) (2.1,-0.1) (2.1,2.1) (-0.1,2.1). By symmetry the SE(3) fit
  // is the identity (the cross-covariance is 1.1 * a symmetric positive matrix), so every corner
  // keeps its error |(0.1, 0.1)| = 0.1 * sqrt(2); Sim(3) scales by 1/1.1 and leaves no error.
  const std::vector<Eigen::Vector3d> ref_p{{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}};
  std::vector<PosePair> pairs;
  for (std::size_t k = 0; k < ref_p.size(); ++k) {
    const Eigen::Vector3d c(1, 1, 0);
    pairs.push_back({static_cast<double>(k), Pose3d(Eigen::Quaterniond::Identity(), c + 1.1 * (ref_p[k] - c)),
                     Pose3d(Eigen::Quaterniond::Identity(), ref_p[k])});
  }
  const AteResult se3 = compute_ate(pairs, AlignMode::kSE3);
  EXPECT_NEAR(se3.translation_m.rmse, 0.1 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(se3.translation_m.min, 0.1 * std::sqrt(2.0), 1e-12);
  EXPECT_LT(se3.alignment.T.translation().norm(), 1e-12);
  const AteResult sim3 = compute_ate(pairs, AlignMode::kSim3);
  EXPECT_NEAR(sim3.alignment.scale, 1.0 / 1.1, 1e-12);
  EXPECT_LT(sim3.translation_m.max, 1e-12);
}

TEST(Ate, TooFewOrCollinearPairsAreErrors) {
  const auto ref = walk();
  const auto pairs = test::zip(ref, ref);
  EXPECT_THROW(compute_ate({}, AlignMode::kNone), EvalError);
  EXPECT_THROW(compute_ate(std::span(pairs).first(2), AlignMode::kSE3), EvalError);
  EXPECT_THROW(compute_ate(std::span(pairs).first(2), AlignMode::kSim3), EvalError);
  EXPECT_EQ(compute_ate(std::span(pairs).first(1), AlignMode::kNone).pairs, 1u);
  // A straight line: the rotation about it is undetermined.
  const auto line = test::sample(0.0, 10.0, 10.0, [](double t) {
    return Pose3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(t, 0.5 * t, 0.0));
  });
  const auto line_pairs = test::zip(line, line);
  EXPECT_THROW(compute_ate(line_pairs, AlignMode::kSE3), EvalError);
  EXPECT_NO_THROW(compute_ate(line_pairs, AlignMode::kNone));
}

}  // namespace
}  // namespace armap::eval
