// The tools under test, as built (tests/tools/CMakeLists.txt passes their paths in), and what
// their tests share.
#pragma once

#include <cstdlib>
#include <string>
#include <vector>

#include "armap/test/run_command.hpp"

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
      {"armap-features", ARMAP_FEATURES_EXE},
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

}  // namespace armap::test
