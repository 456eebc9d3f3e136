// Pairwise consistency: loops that agree with each other and the odometry are kept, a wrong one among
// them is rejected, and the cycle error is exactly the disagreement.
#include "armap/loop/pairwise_consistency.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace armap::loop {
namespace {

// A walk that goes east along y = 0 (submaps 0..9, one per 3 m) and comes back west along y = 1
// (submaps 10..19), the odometry drifting 1 cm per submap in x on the way back.
std::vector<SubmapOdometry> walk(std::vector<Pose3d>& truth) {
  std::vector<SubmapOdometry> odom;
  for (int k = 0; k < 20; ++k) {
    const bool back = k >= 10;
    const double x = back ? 3.0 * (19 - k) : 3.0 * k;
    const Pose3d T = Pose3d::from_xyz_rpy({x, back ? 1.0 : 0.0, 0.0}, 0, 0, back ? 3.14159 : 0.0);
    truth.push_back(T);
    const double drift = back ? 0.01 * (k - 9) : 0.0;
    odom.push_back({Pose3d(T.rotation(), T.translation() + Eigen::Vector3d(drift, 0, 0)), 3.0 * k});
  }
  return odom;
}

// An accepted loop between older and newer measuring the true relative pose, times `error`.
LoopResult loop(std::size_t older, std::size_t newer, const std::vector<Pose3d>& truth,
                const std::vector<SubmapOdometry>& odom, const Pose3d& error = Pose3d::identity()) {
  LoopResult r;
  r.candidate.older = older;
  r.candidate.newer = newer;
  r.candidate.path_between_m = odom[newer].path_m - odom[older].path_m;
  r.T_older_newer = truth[older].inverse() * truth[newer] * error;
  r.verdict = Verdict::kAccepted;
  r.information = gicp::Matrix6d::Identity();
  return r;
}

TEST(PairwiseConsistency, TwoTrueLoopsCloseTheirCycle) {
  std::vector<Pose3d> truth;
  const auto odom = walk(truth);
  const LoopResult a = loop(2, 17, truth, odom), b = loop(4, 15, truth, odom);
  // The cycle's error is the odometry's drift between 15 and 17 (2 cm) and nothing else.
  EXPECT_NEAR(cycle_error(a, b, odom).translation_m, 0.02, 1e-9);
  EXPECT_NEAR(cycle_error(a, b, odom).rotation_rad, 0.0, 1e-9);
  EXPECT_TRUE(pairwise_consistent(a, b, odom, DriftModel{}));
  // Its bound: the drift model over the two odometry stretches, 6 m each.
  const DriftModel drift;
  EXPECT_NEAR(cycle_bound(a, b, odom, drift).translation_m, drift.translation_floor_m + drift.translation_per_m * 12.0, 1e-9);
}

TEST(PairwiseConsistency, AWrongLoopAmongConsistentOnesIsRejected) {
  std::vector<Pose3d> truth;
  const auto odom = walk(truth);
  std::vector<LoopResult> results;
  for (std::size_t k = 1; k <= 6; ++k) results.push_back(loop(k, 19 - k, truth, odom));
  // Registered one bay (1.5 m) off along the walk: fits the place as well, disagrees with the rest.
  results.push_back(loop(3, 15, truth, odom, Pose3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(1.5, 0, 0))));
  // Not accepted: left as it is.
  LoopResult refused = loop(7, 12, truth, odom, Pose3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(5, 0, 0)));
  refused.verdict = Verdict::kLowOverlap;
  refused.information.setZero();
  results.push_back(refused);

  const PairwiseOutcome out = apply_pairwise_consistency(results, odom);
  EXPECT_TRUE(out.exact);
  EXPECT_EQ(out.kept, (std::vector<std::size_t>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(out.rejected, (std::vector<std::size_t>{6}));
  EXPECT_EQ(results[6].verdict, Verdict::kPairwiseInconsistent);
  EXPECT_TRUE(results[6].information.isZero());
  EXPECT_EQ(results[7].verdict, Verdict::kLowOverlap);
  for (std::size_t k = 0; k < 6; ++k) EXPECT_TRUE(results[k].accepted());
}

TEST(PairwiseConsistency, TheLargerConsistentGroupWins) {
  // Two wrong loops that agree with each other (both one bay off) against three right ones.
  std::vector<Pose3d> truth;
  const auto odom = walk(truth);
  const Pose3d bay(Eigen::Quaterniond::Identity(), Eigen::Vector3d(1.5, 0, 0));
  std::vector<LoopResult> results{loop(1, 18, truth, odom, bay), loop(2, 17, truth, odom), loop(3, 16, truth, odom),
                                  loop(4, 15, truth, odom, bay), loop(5, 14, truth, odom)};
  const PairwiseOutcome out = apply_pairwise_consistency(results, odom);
  EXPECT_EQ(out.kept, (std::vector<std::size_t>{1, 2, 4}));
  EXPECT_EQ(out.rejected, (std::vector<std::size_t>{0, 3}));
}

TEST(PairwiseConsistency, NoneOrOneLoopIsKeptAsItIs) {
  std::vector<Pose3d> truth;
  const auto odom = walk(truth);
  std::vector<LoopResult> none;
  EXPECT_TRUE(apply_pairwise_consistency(none, odom).kept.empty());
  std::vector<LoopResult> one{loop(2, 17, truth, odom)};
  EXPECT_EQ(apply_pairwise_consistency(one, odom).kept, (std::vector<std::size_t>{0}));
}

TEST(PairwiseConsistency, ASubmapWithoutOdometryIsAnError) {
  std::vector<Pose3d> truth;
  const auto odom = walk(truth);
  std::vector<LoopResult> results{loop(2, 17, truth, odom), loop(4, 15, truth, odom)};
  results[1].candidate.newer = 40;
  EXPECT_THROW(apply_pairwise_consistency(results, odom), std::out_of_range);
}

}  // namespace
}  // namespace armap::loop
