// Association: estimated poses meet the reference interpolated at their own time, and poses in
// holes or outside the reference are dropped rather than bridged.
#include "armap/eval/association.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "trajectory_fixtures.hpp"

namespace armap::eval {
namespace {

constexpr double kT0 = 1778578203.97;  // TST seconds, as the simulator writes them

// Constant velocity and constant rotation rate about a fixed axis: linear interpolation and slerp
// are exact for it, so the interpolated reference must equal the analytic pose.
Pose3d uniform_motion(double t) {
  return {so3_exp(Eigen::Vector3d(0.1, -0.2, 0.5) * t), Eigen::Vector3d(1.2, -0.4, 0.05) * t};
}

// 1e-9 s in TST seconds near 1.8e9 is ~4 ulp of the time itself: positions agree to ~1e-6 m.
constexpr double kPosTol = 1e-6;
constexpr double kRotTol = 1e-6;

TEST(Associate, InterpolatesTheReferenceAtEstimateTimes) {
  const auto ref = test::sample(kT0, 10.0, 200.0, uniform_motion);
  std::vector<StampedPose> est;
  for (double dt = 0.0123; dt < 9.99; dt += 0.1) est.push_back({kT0 + dt, Pose3d()});
  const auto pairs = associate(est, ref);
  ASSERT_EQ(pairs.size(), est.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    EXPECT_EQ(pairs[k].t_s, est[k].t_s);
    const Pose3d want = uniform_motion(est[k].t_s - kT0);
    EXPECT_LT((pairs[k].ref.translation() - want.translation()).norm(), kPosTol);
    EXPECT_LT(rotation_angle_between(pairs[k].ref.rotation(), want.rotation()), kRotTol);
  }
}

TEST(Associate, HandComputedMidpoint) {
  // Reference at t = 0 (origin, identity) and t = 0.01 (x = 2 m, yaw 90 deg). An estimate at
  // t = 0.0025 is a quarter of the way: x = 0.5 m, yaw 22.5 deg.
  const std::vector<StampedPose> ref{{0.0, Pose3d()},
                                     {0.01, Pose3d(test::yaw(std::numbers::pi / 2), Eigen::Vector3d(2, 0, 0))}};
  const std::vector<StampedPose> est{{0.0025, Pose3d()}};
  const auto pairs = associate(est, ref);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_NEAR(pairs[0].ref.translation().x(), 0.5, 1e-12);
  EXPECT_NEAR(test::deg(so3_log(pairs[0].ref.rotation()).z()), 22.5, 1e-9);
}

TEST(Associate, ExactSampleTimesTakeTheSampleItself) {
  const auto ref = test::sample(kT0, 1.0, 200.0, uniform_motion);
  const std::vector<StampedPose> est{ref.front(), ref[100], ref.back()};
  const auto pairs = associate(est, ref);
  ASSERT_EQ(pairs.size(), 3u);
  EXPECT_EQ(pairs[0].ref.translation(), ref.front().pose.translation());
  EXPECT_EQ(pairs[1].ref.translation(), ref[100].pose.translation());
  EXPECT_EQ(pairs[2].ref.translation(), ref.back().pose.translation());
}

TEST(Associate, DropsPosesOutsideTheReferenceOrInItsHoles) {
  auto ref = test::sample(kT0, 10.0, 200.0, uniform_motion);
  // A 0.5 s hole in the reference from t0+4.0 to t0+4.5 (samples strictly between removed).
  std::erase_if(ref, [](const StampedPose& p) { return p.t_s > kT0 + 4.001 && p.t_s < kT0 + 4.499; });
  const std::vector<StampedPose> est{
      {kT0 - 0.001, Pose3d()},  // before the reference
      {kT0 + 3.9, Pose3d()},    // inside, kept
      {kT0 + 4.01, Pose3d()},   // 0.01 s after the last sample before the hole, 0.49 s before the next
      {kT0 + 4.25, Pose3d()},   // middle of the hole
      {kT0 + 4.49, Pose3d()},   // 0.01 s before the sample after the hole
      {kT0 + 4.6, Pose3d()},    // inside again, kept
      {kT0 + 10.001, Pose3d()}  // after the reference
  };
  const auto pairs = associate(est, ref, 0.02);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].t_s, kT0 + 3.9);
  EXPECT_EQ(pairs[1].t_s, kT0 + 4.6);
  // A gap allowance wider than the hole bridges it.
  EXPECT_EQ(associate(est, ref, 0.6).size(), 5u);
}

TEST(Associate, EmptyInputsGiveNoPairs) {
  const auto ref = test::sample(kT0, 1.0, 200.0, uniform_motion);
  EXPECT_TRUE(associate({}, ref).empty());
  EXPECT_TRUE(associate(ref, {}).empty());
}

TEST(Associate, UnsortedOrNonFiniteTimesAreErrors) {
  const auto ref = test::sample(kT0, 1.0, 200.0, uniform_motion);
  std::vector<StampedPose> est{{kT0 + 0.5, Pose3d()}, {kT0 + 0.4, Pose3d()}};
  EXPECT_THROW(associate(est, ref), EvalError);
  EXPECT_THROW(associate(ref, est), EvalError);
  est = {{kT0 + 0.5, Pose3d()}, {kT0 + 0.5, Pose3d()}};  // duplicate stamp
  EXPECT_THROW(associate(est, ref), EvalError);
  est = {{std::nan(""), Pose3d()}};
  EXPECT_THROW(associate(est, ref), EvalError);
  EXPECT_THROW(associate(ref, ref, 0.0), EvalError);
  EXPECT_THROW(associate(ref, ref, -1.0), EvalError);
}

}  // namespace
}  // namespace armap::eval
