// What the tool tests share: the tools as built (tests/tools/CMakeLists.txt passes their paths
// in), shell quoting, and a suite fixture with one small simulated bundle.
#pragma once

#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "armap/test/run_command.hpp"
#include "armap/test/scratch_dir.hpp"

namespace armap::test {

struct ToolExe {
  const char* name;
  const char* path;
};

inline const std::vector<ToolExe>& all_tools() {
  static const std::vector<ToolExe> tools = {
      {"armap-sim", ARMAP_SIM_EXE},         {"armap-bundle", ARMAP_BUNDLE_EXE},
      {"armap-decode", ARMAP_DECODE_EXE},   {"armap-mti3-emulator", ARMAP_MTI3_EMULATOR_EXE},
      {"armap-odom", ARMAP_ODOM_EXE},       {"armap-eval", ARMAP_EVAL_EXE},
      {"armap-features", ARMAP_FEATURES_EXE}, {"armap-replay", ARMAP_REPLAY_EXE},
      {"armap-map", ARMAP_MAP_EXE},
  };
  return tools;
}

inline std::string source_dir() {
  const char* s = std::getenv("ARMAP_SOURCE_DIR");
  return s != nullptr ? s : ".";
}

// A command line with its words quoted for sh.
inline std::string shell_words(const std::vector<std::string>& words) {
  std::string s;
  for (const std::string& w : words) {
    std::string q = "'";
    for (char c : w) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    s += (s.empty() ? "" : " ") + q + "'";
  }
  return s;
}

// exe with args, stdout and stderr apart (scratch: a writable folder).
inline SplitResult run_tool(const char* exe, const std::vector<std::string>& args, const std::string& scratch) {
  std::vector<std::string> words = {exe};
  words.insert(words.end(), args.begin(), args.end());
  return run_command_split(shell_words(words), scratch);
}

// A test suite whose tests share one simulated bundle (office, no map, no lens images: these
// suites test the streams) of kSeconds with kSeed, made once in a scratch folder that goes with
// the suite.
template <int kSeconds, int kSeed>
class BundleSuite : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir("armap_tool_suite");
    bundle_ = dir_->path("b");
    const CommandResult r =
        run_command(shell_words({ARMAP_SIM_EXE, "--duration", std::to_string(kSeconds), "--seed",
                                 std::to_string(kSeed), "--out", bundle_, "--no-map", "--no-images", "--quiet"}));
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static SplitResult tool(const char* exe, const std::vector<std::string>& args) {
    return run_tool(exe, args, dir_->path());
  }

  static inline ScratchDir* dir_ = nullptr;
  static inline std::string bundle_;
};

}  // namespace armap::test
