// armap-features on the command-line policy: threshold options refuse NaN and out-of-range values
// (exit 2), a bundle without lidar data is a failure (exit 1), --opt=value runs, results go to
// stdout and progress to stderr.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "armap/test/scratch_dir.hpp"
#include "../tool_test.hpp"

namespace armap::test {
namespace {

namespace fs = std::filesystem;

SplitResult features(const ScratchDir& dir, const std::vector<std::string>& args) {
  return run_tool(ARMAP_FEATURES_EXE, args, dir.path());
}

TEST(FeaturesCli, ThresholdsAreFiniteAndInRange) {
  const ScratchDir dir("armap_features_cli");
  const std::string b = dir.path();
  for (const auto& [args, reason] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--alpha-planar", "nan"}, "--alpha-planar: nan is not a finite number"},
           {{"--alpha-edge=-1"}, "--alpha-edge: -1 is out of range: expected 0 <= x <= 1e+06"},
           {{"--min-range", "100"}, "--min-range: 100 is out of range: expected 0 <= x < 100"},
           {{"--radius", "0"}, "--radius: 0 is out of range: expected 0 < x <= 10"},
           {{"--max-scans", "0"}, "--max-scans: 0 is out of range"},
           {{"--max-scans", "ten"}, "--max-scans: expected a whole number"},
       }) {
    std::vector<std::string> all = {b};
    all.insert(all.end(), args.begin(), args.end());
    const SplitResult r = features(dir, all);
    EXPECT_EQ(r.exit_code, 2) << reason << ": " << r.err;
    EXPECT_NE(r.err.find(reason), std::string::npos) << r.err;
  }
}

TEST(FeaturesCli, RunsWithOptEqualsValueAndFailsOnANonBundle) {
  const ScratchDir dir("armap_features_cli");
  const std::string bundle = dir.path("b");
  ASSERT_EQ(run_command(shell_words({ARMAP_SIM_EXE, "--duration", "1", "--out", bundle, "--no-map", "--quiet"})).exit_code,
            0);
  const SplitResult r = features(dir, {bundle, "--max-scans=6", "--alpha-planar=0.002"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("6 complete scans"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("scans 6, per scan: points"), std::string::npos) << r.out;
  EXPECT_EQ(r.err.rfind("armap-features: done in "), 0u) << r.err;
  const SplitResult bad = features(dir, {dir.path("nothing_here")});
  EXPECT_EQ(bad.exit_code, 1) << bad.err;
  EXPECT_EQ(bad.err.rfind("armap-features: ", 0), 0u) << bad.err;
}

}  // namespace
}  // namespace armap::test
