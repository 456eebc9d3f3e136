// armap-odom in corridor rings (hardening issue, section 1): a walk along a corridor must not
// shrink (the long axis is observed only by door frames and end walls), the bare straight must be
// flagged degenerate, and the tilted lidar must not make it worse than the horizontal one alone.
//
// The walks use seed 4, which no figure in docs/odometry.md was measured on (those are seeds 1-3),
// so nothing here was tuned on the walk it checks. The bounds are the targets: ATE RMSE at
// most 2 cm, scale error under 0.1 %. Both lidars against one: per run the two differ by a few
// millimetres either way on seeds 1-3 (docs/odometry.md, "Corridor rings"), so "at least as good"
// is checked with a 3 mm allowance.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "odom_run.hpp"

namespace {

namespace fs = std::filesystem;
using armap::eval::AlignMode;
using armap::test::count_flag;
using armap::test::count_health;
using armap::test::run_odom;
using armap::test::simulate_bundle;

constexpr int kUnseenSeed = 4;
constexpr double kDurationS = 75.0;  // the first 44 m straight of the narrow ring, its turns and more

double scale_error(const armap::test::OdomRun& r) {
  // Sim(3) aligns scale * estimate to the truth: 1 / scale - 1 is how much longer the estimate is.
  return 1.0 / r.ate.alignment.scale - 1.0;
}

// The figures, for whoever reruns this to compare with docs/odometry.md.
void report(const char* name, const armap::test::OdomRun& r) {
  std::printf("%s: ATE %.4f m, scale %+.3f %%, degenerate %d, mount %s at %.1f s\n", name,
              r.ate.translation_m.rmse, 100.0 * scale_error(r), count_flag(r, "degenerate"),
              r.summary["mount_calibration"].value("state", "?").c_str(),
              r.summary["mount_calibration"].value("decided_after_s", 0.0));
}

void expect_corridor_budget(const armap::test::OdomRun& r) {
  ASSERT_EQ(r.command.exit_code, 0) << r.command.output;
  EXPECT_EQ(count_health(r, "lost"), 0);
  EXPECT_LE(r.ate.translation_m.rmse, 0.02);
  EXPECT_LT(std::abs(scale_error(r)), 0.001) << "scale error " << scale_error(r);
  EXPECT_EQ(r.summary["mount_calibration"]["state"], "calibrated") << r.summary.dump();
}

TEST(OdomCorridor, BareNarrowRingKeepsItsLengthAndIsFlagged) {
  const fs::path bundle = simulate_bundle("corridor_narrow", "corridor_narrow", kUnseenSeed, kDurationS);
  const auto both = run_odom(bundle, "narrow_both", "--no-scans --no-map", AlignMode::kSim3);
  report("corridor_narrow seed 4, both lidars", both);
  expect_corridor_budget(both);
  // 44 m of bare walls between closed ends: the axis is weak for part of every straight.
  EXPECT_GT(count_flag(both, "degenerate"), 20);
  const auto horizontal =
      run_odom(bundle, "narrow_horizontal", "--no-scans --no-map --lidars horizontal", AlignMode::kSim3);
  ASSERT_EQ(horizontal.command.exit_code, 0) << horizontal.command.output;
  report("corridor_narrow seed 4, horizontal lidar", horizontal);
  EXPECT_LE(both.ate.translation_m.rmse, horizontal.ate.translation_m.rmse + 0.003)
      << "both " << both.ate.translation_m.rmse << " horizontal " << horizontal.ate.translation_m.rmse;
}

TEST(OdomCorridor, RingWithOpenPlanEndsKeepsItsLength) {
  const fs::path bundle = simulate_bundle("corridor_ring", "corridor_ring", kUnseenSeed, kDurationS);
  const auto both = run_odom(bundle, "ring_both", "--no-scans --no-map", AlignMode::kSim3);
  report("corridor_ring seed 4, both lidars", both);
  expect_corridor_budget(both);
}

}  // namespace
