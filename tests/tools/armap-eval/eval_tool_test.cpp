// armap-eval run as a user runs it: figures in the table and the JSON, the aligned estimate, the
// BUNDLE_DIR ODOM_DIR shorthand, and exit 1 with a message naming the problem for bad input.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "armap/test/run_command.hpp"
#include <nlohmann/json.hpp>

#include "armap/eval/trajectory.hpp"
#include "armap/io/tum.hpp"
#include "armap/test/file_bytes.hpp"
#include "armap/test/scratch_dir.hpp"
#include "trajectory_fixtures.hpp"

namespace armap::eval {
namespace {

namespace fs = std::filesystem;

using armap::test::CommandResult;

CommandResult run_eval(const std::string& args) { return armap::test::run_command(std::string(ARMAP_EVAL_EXE) + " " + args); }

constexpr double kT0 = 1778578203.970122814;

void write_traj(const std::string& path, const std::vector<StampedPose>& poses) {
  std::vector<io::TumPose> out;
  for (const auto& p : poses) out.push_back({p.t_s, p.pose});
  io::write_tum(path, out);
}

// Ground truth at 200 Hz for 60 s; the estimate at 10 Hz, the same walk seen from another map
// frame (a rigid motion), so after SE(3) alignment every error is round-off.
struct Fixture {
  armap::test::ScratchDir dir{"eval_tool"};
  std::string ref = dir.path("bundle/ground_truth/trajectory.tum");
  std::string est = dir.path("odom/trajectory.tum");
  Pose3d T_est_ref;
  Fixture() {
    fs::create_directories(dir.path("bundle/ground_truth"));
    fs::create_directories(dir.path("odom"));
    write_traj(ref, test::sample(kT0, 60.0, 200.0, test::wobbly_walk));
    std::mt19937 rng(2);
    T_est_ref = test::random_pose(rng, 30.0);
    // Estimate stamps fall between ground-truth samples (2.1 ms after one), so association interpolates.
    auto est_poses = test::sample(kT0 + 0.0021, 59.9, 10.0, [](double tau) { return test::wobbly_walk(tau + 0.0021); });
    for (auto& p : est_poses) p.pose = T_est_ref * p.pose;
    write_traj(est, est_poses);
  }
};

TEST(EvalTool, RigidlyMovedEstimateHasNoErrorAfterAlignment) {
  Fixture f;
  const std::string json = f.dir.path("eval.json");
  const std::string aligned = f.dir.path("aligned.tum");
  const CommandResult r = run_eval("--ref " + f.ref + " --est " + f.est + " --json " + json + " --aligned " + aligned);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("ATE translation"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("drift 10 m"), std::string::npos) << r.output;
  const nlohmann::json j = nlohmann::json::parse(armap::test::read_text(json));
  EXPECT_EQ(j["pairs"].get<int>(), 600);
  EXPECT_EQ(j["estimate_poses"].get<int>(), 600);
  EXPECT_EQ(j["reference_poses"].get<int>(), 12001);
  // Interpolating 200 Hz ground truth of a walk: chord vs arc over 5 ms is below a micrometre.
  EXPECT_LT(j["ate"]["translation_m"]["max"].get<double>(), 1e-5);
  EXPECT_LT(j["ate"]["rotation_deg"]["max"].get<double>(), 1e-3);
  EXPECT_GT(j["drift"]["segments"].get<int>(), 0);
  EXPECT_LT(j["drift"]["translation_pct"]["max"].get<double>(), 1e-3);
  EXPECT_NEAR(j["duration_s"].get<double>(), 59.9, 1e-6);
  // The aligned estimate lies on the ground truth.
  const auto back = load_tum_trajectory(aligned);
  ASSERT_EQ(back.size(), 600u);
  const Pose3d want = test::wobbly_walk(back[100].t_s - kT0);
  EXPECT_LT((back[100].pose.translation() - want.translation()).norm(), 1e-5);
}

TEST(EvalTool, ShorthandReadsTheBundleLayoutAndWritesEvalJson) {
  Fixture f;
  const CommandResult r = run_eval(f.dir.path("bundle") + " " + f.dir.path("odom") + " --align sim3 --segment 5");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(armap::test::read_text(f.dir.path("odom/eval.json")));
  EXPECT_EQ(j["alignment"]["mode"], "sim3");
  EXPECT_NEAR(j["alignment"]["scale"].get<double>(), 1.0, 1e-6);
  EXPECT_EQ(j["drift"]["segment_m"].get<double>(), 5.0);
}

TEST(EvalTool, WithoutAlignmentTheRigidOffsetShows) {
  Fixture f;
  const std::string json = f.dir.path("none.json");
  ASSERT_EQ(run_eval("--ref " + f.ref + " --est " + f.est + " --align none --json " + json).exit_code, 0);
  const nlohmann::json j = nlohmann::json::parse(armap::test::read_text(json));
  EXPECT_GT(j["ate"]["translation_m"]["min"].get<double>(), 0.0);
  // Relative errors do not see a rigid motion of the whole estimate.
  EXPECT_LT(j["rpe"]["translation_m"]["max"].get<double>(), 1e-5);
}

// An odometry run that stopped early leaves trajectory.tum.partial and no trajectory.tum
// (odometry_output.hpp): refused with exit 1 and the reason, scored only with --allow-partial.
TEST(EvalTool, AnIncompleteOdometryRunIsRefusedUnlessAllowed) {
  Fixture f;
  fs::rename(f.est, f.est + ".partial");
  CommandResult r = run_eval(f.dir.path("bundle") + " " + f.dir.path("odom"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("trajectory.tum.partial: the odometry run did not complete (600 poses written before it "
                          "stopped, no trajectory.tum); pass --allow-partial to score it anyway"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(f.dir.path("odom/eval.json")));
  r = run_eval("--ref " + f.ref + " --est " + f.est + ".partial");  // named directly: refused as well
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("did not complete"), std::string::npos) << r.output;
  r = run_eval("--ref " + f.ref + " --est " + f.est);  // the complete name that is not there
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("did not complete"), std::string::npos) << r.output;

  r = run_eval(f.dir.path("bundle") + " " + f.dir.path("odom") + " --allow-partial");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(nlohmann::json::parse(armap::test::read_text(f.dir.path("odom/eval.json")))["pairs"].get<int>(), 600);
  // sharpness reads the same trajectory: refused the same way.
  r = run_eval("sharpness " + f.dir.path("odom"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("did not complete"), std::string::npos) << r.output;
}

TEST(EvalTool, BadInputExitsOneWithAReason) {
  Fixture f;
  CommandResult r = run_eval("--ref " + f.ref + " --est " + f.dir.path("nope.tum"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("nope.tum: no such file"), std::string::npos) << r.output;

  armap::test::write_text(f.dir.path("nan.tum"), "# t x y z qx qy qz qw\n1 0 0 0 0 0 0 1\n2 0 nan 0 0 0 0 1\n");
  r = run_eval("--ref " + f.ref + " --est " + f.dir.path("nan.tum"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("nan.tum:3"), std::string::npos) << r.output;

  armap::test::write_text(f.dir.path("empty.tum"), "");
  r = run_eval("--ref " + f.dir.path("empty.tum") + " --est " + f.est);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("no poses"), std::string::npos) << r.output;

  // The estimate in host time instead of TST: nothing associates, and both ranges are shown.
  auto shifted = load_tum_trajectory(f.est);
  for (auto& p : shifted) p.t_s -= 1.0e9;
  write_traj(f.dir.path("host.tum"), shifted);
  r = run_eval("--ref " + f.ref + " --est " + f.dir.path("host.tum"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("time bases differ"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("= 1778578203.97"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("= 778578203.97"), std::string::npos) << r.output;

  // Two poses cannot be aligned.
  auto two = load_tum_trajectory(f.est);
  two.resize(2);
  write_traj(f.dir.path("two.tum"), two);
  r = run_eval("--ref " + f.ref + " --est " + f.dir.path("two.tum"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("at least 3"), std::string::npos) << r.output;

}

TEST(EvalTool, UsageErrorsExitTwo) {
  Fixture f;
  EXPECT_EQ(run_eval("--ref " + f.ref + " --est " + f.est + " --align affine").exit_code, 2);
  EXPECT_EQ(run_eval("--ref " + f.ref + " --est " + f.est + " --bogus").exit_code, 2);
  EXPECT_EQ(run_eval("--ref " + f.ref).exit_code, 2);
  EXPECT_EQ(run_eval("--ref " + f.ref + " --est " + f.est + " --delta nan").exit_code, 2);
  EXPECT_EQ(run_eval("--ref=" + f.ref + " --est=" + f.est + " --segment=0").exit_code, 2);
  EXPECT_EQ(run_eval("--ref=" + f.ref + " --est=" + f.est + " --max-gap=0.05").exit_code, 0);
}

}  // namespace
}  // namespace armap::eval
