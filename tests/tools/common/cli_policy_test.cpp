// The command-line policy, the same for every tool: --version and --help on stdout with exit 0,
// unknown options, extra arguments and malformed numbers on stderr with exit 2, both option
// spellings, and a version that names the checkout it was built from.
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "armap/test/scratch_dir.hpp"
#include "../tool_test.hpp"

namespace armap::test {
namespace {

TEST(CliPolicy, EveryToolPrintsItsVersionOnStdout) {
  const ScratchDir dir("armap_cli_policy");
  const std::regex line(R"(^armap-[a-z0-9-]+ \d+\.\d+\.\d+ \((git [0-9a-zA-Z.\-]+(, dirty)?|no git information)\)\n$)");
  for (const ToolExe& t : all_tools()) {
    const SplitResult r = run_command_split(shell_words({t.path, "--version"}), dir.path());
    EXPECT_EQ(r.exit_code, 0) << t.name << r.err;
    EXPECT_TRUE(std::regex_match(r.out, line)) << t.name << ": " << r.out;
    EXPECT_EQ(r.out.rfind(std::string(t.name) + " ", 0), 0u) << r.out;
    EXPECT_EQ(r.err, "") << t.name;
  }
}

TEST(CliPolicy, VersionNamesTheCommitItWasBuiltFrom) {
  if (!have_tool("git")) GTEST_SKIP() << "git not installed";
  const CommandResult head = run_command(shell_words({"git", "-C", source_dir(), "rev-parse", "--short=7", "HEAD"}), false);
  if (head.exit_code != 0) GTEST_SKIP() << "the source tree is not a git checkout";
  const std::string commit = head.output.substr(0, head.output.find('\n'));
  const CommandResult v = run_command(shell_words({ARMAP_SIM_EXE, "--version"}), false);
  // describe is the commit itself or TAG-N-g<commit>; a later commit than the build's fails here
  // until the next build, which is the point of regenerating it on every build.
  EXPECT_NE(v.output.find(commit), std::string::npos) << v.output << " vs HEAD " << commit;
}

TEST(CliPolicy, EveryToolPrintsHelpWithTheExitStatuses) {
  const ScratchDir dir("armap_cli_policy");
  for (const ToolExe& t : all_tools()) {
    for (const char* flag : {"--help", "-h"}) {
      const SplitResult r = run_command_split(shell_words({t.path, flag}), dir.path());
      EXPECT_EQ(r.exit_code, 0) << t.name << r.err;
      EXPECT_NE(r.out.find("Usage: " + std::string(t.name)), std::string::npos) << t.name << ": " << r.out;
      EXPECT_NE(r.out.find("--version"), std::string::npos) << t.name;
      EXPECT_NE(r.out.find("Exit status: 0 done; 1 failure"), std::string::npos) << t.name << ": " << r.out;
      EXPECT_EQ(r.err, "") << t.name;
    }
  }
}

TEST(CliPolicy, EveryToolRefusesAnUnknownOptionWithExitTwoOnStderr) {
  const ScratchDir dir("armap_cli_policy");
  for (const ToolExe& t : all_tools()) {
    const SplitResult r = run_command_split(shell_words({t.path, "--no-such-option"}), dir.path());
    EXPECT_EQ(r.exit_code, 2) << t.name << r.err;
    EXPECT_EQ(r.out, "") << t.name;
    EXPECT_EQ(r.err.rfind(std::string(t.name) + ": ", 0), 0u) << t.name << ": " << r.err;
    EXPECT_NE(r.err.find("--no-such-option"), std::string::npos) << t.name << ": " << r.err;
  }
}

TEST(CliPolicy, ExtraPositionalArgumentsAreUsageErrors) {
  const ScratchDir dir("armap_cli_policy");
  const std::string d = dir.path();
  const std::vector<std::vector<std::string>> commands = {
      {ARMAP_SIM_EXE, "--out", d + "/b", "stray"},
      {ARMAP_BUNDLE_EXE, "check", d, "stray"},
      {ARMAP_BUNDLE_EXE, "info", d, "stray"},
      {ARMAP_DECODE_EXE, d, "stray", "--lidar", "lidar_h", "-o", d + "/o"},
      {ARMAP_ODOM_EXE, d, "stray", "-o", d + "/o"},
      {ARMAP_MAP_EXE, d, "stray", "-o", d + "/o"},
      {ARMAP_EVAL_EXE, d, d, "stray"},
      {ARMAP_EVAL_EXE, "sharpness", d, "stray"},
      {ARMAP_FEATURES_EXE, d, "stray"},
      {ARMAP_MTI3_EMULATOR_EXE, "--link", d + "/imu", "stray"},
      {ARMAP_REPLAY_EXE, d, "stray"},
  };
  for (const auto& c : commands) {
    const SplitResult r = run_command_split(shell_words(c), d);
    EXPECT_EQ(r.exit_code, 2) << c[0] << ": " << r.err;
    EXPECT_NE(r.err.find("stray"), std::string::npos) << c[0] << ": " << r.err;
  }
}

TEST(CliPolicy, MissingRequiredArgumentsAreUsageErrors) {
  const ScratchDir dir("armap_cli_policy");
  for (const std::vector<std::string>& c : std::vector<std::vector<std::string>>{
           {ARMAP_SIM_EXE},
           {ARMAP_BUNDLE_EXE},
           {ARMAP_BUNDLE_EXE, "check"},
           {ARMAP_BUNDLE_EXE, "frobnicate", dir.path()},
           {ARMAP_DECODE_EXE, dir.path(), "-o", dir.path("o")},
           {ARMAP_ODOM_EXE, dir.path()},
           {ARMAP_MAP_EXE, dir.path()},
           {ARMAP_EVAL_EXE},
           {ARMAP_EVAL_EXE, dir.path()},
           {ARMAP_FEATURES_EXE},
           {ARMAP_MTI3_EMULATOR_EXE},
           {ARMAP_REPLAY_EXE},
       }) {
    const SplitResult r = run_command_split(shell_words(c), dir.path());
    EXPECT_EQ(r.exit_code, 2) << shell_words(c) << ": " << r.err;
    EXPECT_EQ(r.out, "") << shell_words(c);
    EXPECT_FALSE(r.err.empty()) << shell_words(c);
  }
}

}  // namespace
}  // namespace armap::test
