// armap-odom's output folder as a user meets it: a complete run (map.ply, summary.json with
// "complete": true, exact-microsecond trajectory), and a run on a disk that fills up: exit 1 with
// the reason, no trajectory.tum, and armap-eval refusing what is left unless --allow-partial.
// The full disk is a real tmpfs, mounted in a private mount namespace (unshare -m) that vanishes
// with the command; the test skips where it cannot mount one (not root, no namespaces).
#include <unistd.h>

#include <filesystem>
#include <string>
#include <utility>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "armap/io/ply.hpp"
#include "armap/io/tum.hpp"
#include "armap/test/file_bytes.hpp"
#include "armap/test/run_command.hpp"
#include "armap/test/scratch_dir.hpp"

namespace {

namespace fs = std::filesystem;
using armap::test::CommandResult;
using armap::test::run_command;

const armap::test::ScratchDir& work() {
  static const armap::test::ScratchDir dir("armap_odom_output");
  return dir;
}

// A 4 s office walk, simulated once per test process.
std::string bundle() {
  const std::string out = work().path("bundle");
  if (!fs::exists(out + "/manifest.json")) {
    const CommandResult r = run_command(std::string(ARMAP_SIM_EXE) + " --scene office --seed 4 --duration 4 --out " +
                                        out + " --quiet --no-map");
    EXPECT_EQ(r.exit_code, 0) << r.output;
  }
  return out;
}

TEST(OdomOutputE2e, ACompleteRunHasTheMapAndTheCompletionMark) {
  const std::string out = work().path("complete");
  const CommandResult r = run_command(std::string(ARMAP_ODOM_EXE) + " " + bundle() + " -o " + out + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("map         map.ply: "), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out + "/trajectory.tum.partial"));
  const auto poses = armap::io::read_tum(out + "/trajectory.tum");
  ASSERT_GT(poses.size(), 30U);
  const nlohmann::json s = nlohmann::json::parse(armap::test::read_text(out + "/summary.json"));
  EXPECT_EQ(s["complete"], true);
  EXPECT_EQ(s["sweeps"].get<std::size_t>(), poses.size());
  EXPECT_EQ(s["map"]["voxel_m"], 0.1);
  const armap::io::PointCloud map = armap::io::read_ply(out + "/map.ply");
  EXPECT_EQ(map.size(), s["map"]["voxels"].get<std::size_t>());
  EXPECT_GT(map.size(), 5000U);
  EXPECT_TRUE(map.stamp_tst_us.has_value());
  // Every trajectory line carries its TST stamp as exact microseconds.
  const std::string text = armap::test::read_text(out + "/trajectory.tum");
  const std::size_t line = text.find('\n') + 1;
  const std::string t = text.substr(line, text.find(' ', line) - line);
  EXPECT_EQ(t.size() - t.find('.'), 7U) << t;

  // A coarser map on request, and none with --no-map.
  const CommandResult coarse =
      run_command(std::string(ARMAP_ODOM_EXE) + " " + bundle() + " -o " + out + " --quiet --no-scans --map-voxel 0.5");
  ASSERT_EQ(coarse.exit_code, 0) << coarse.output;
  EXPECT_LT(armap::io::read_ply(out + "/map.ply").size(), map.size() / 5);
  EXPECT_FALSE(fs::exists(out + "/scans"));  // the earlier run's scans are gone, not mixed in
  const CommandResult none =
      run_command(std::string(ARMAP_ODOM_EXE) + " " + bundle() + " -o " + out + " --quiet --no-scans --no-map");
  ASSERT_EQ(none.exit_code, 0) << none.output;
  EXPECT_FALSE(fs::exists(out + "/map.ply"));
  // A voxel of 0 m is a usage error (README, "Command-line policy").
  EXPECT_EQ(run_command(std::string(ARMAP_ODOM_EXE) + " " + bundle() + " -o " + out + " --map-voxel 0").exit_code, 2);
}

TEST(OdomOutputE2e, AFullDiskFailsTheRunAndArmapEvalRefusesWhatIsLeft) {
  if (::geteuid() != 0) GTEST_SKIP() << "mounting a tmpfs needs root";
  if (run_command("unshare -m true").exit_code != 0) GTEST_SKIP() << "no mount namespaces here (unshare -m)";
  const std::string b = bundle();
  const std::string mnt = work().path("tmpfs");
  fs::create_directories(mnt);
  // Sizes at which the disk fills in the sweeps, the map, the scans; the last is large enough.
  int failed = 0;
  const std::pair<const char*, const char*> cases[] = {
      {"16k", "--no-scans"}, {"48k", "--no-scans"}, {"120k", "--no-scans"}, {"2m", ""}, {"8m", "--no-scans"}};
  for (const auto& [size, options] : cases) {
    const std::string out = mnt + "/odom";
    const std::string script =
        "mount -t tmpfs -o size=" + std::string(size) + " tmpfs " + mnt + " || exit 99; " + ARMAP_ODOM_EXE + " " + b +
        " -o " + out + " --quiet " + options + "; echo \"odom-exit=$?\"; " + ARMAP_EVAL_EXE + " " + b + " " + out +
        " --json /dev/null; echo \"eval-exit=$?\"; ls " + out;
    const CommandResult r = run_command("unshare -m sh -c '" + script + "'");
    if (r.exit_code == 99) GTEST_SKIP() << "cannot mount a tmpfs: " << r.output;
    if (r.output.find("odom-exit=0") != std::string::npos) {
      EXPECT_NE(r.output.find("eval-exit=0"), std::string::npos) << size << ": " << r.output;
      continue;
    }
    ++failed;
    EXPECT_NE(r.output.find("odom-exit=1"), std::string::npos) << size << ": " << r.output;
    EXPECT_NE(r.output.find("armap-odom: "), std::string::npos) << size << ": " << r.output;
    EXPECT_NE(r.output.find("No space left on device"), std::string::npos) << size << ": " << r.output;
    EXPECT_NE(r.output.find("eval-exit=1"), std::string::npos) << size << ": " << r.output;
    EXPECT_NE(r.output.find("the odometry run did not complete"), std::string::npos) << size << ": " << r.output;
    EXPECT_EQ(r.output.find("\ntrajectory.tum\n"), std::string::npos) << size << ": " << r.output;
  }
  EXPECT_GE(failed, 3);
  EXPECT_LE(failed, 4);  // the 8 MB run completes
}

}  // namespace
