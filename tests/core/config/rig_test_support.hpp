// Helpers shared by the rig config tests: the repo's real rig file and text surgery on it.
//
// Error tests mutate the real firmware_config/rig.yaml by string replacement so each test reads
// as "change this line, expect that message", and they compute expected line numbers from the
// mutated text so a comment added to rig.yaml does not break them.
#pragma once

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "armap/config/rig_config.hpp"

namespace armap::config::testing {

inline std::string source_dir() {
  const char* dir = std::getenv("ARMAP_SOURCE_DIR");
  if (dir == nullptr) {
    ADD_FAILURE() << "ARMAP_SOURCE_DIR is not set (armap_test sets it; run through ctest)";
    return ".";
  }
  return dir;
}

inline std::string real_rig_path() { return source_dir() + "/firmware_config/rig.yaml"; }

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << "cannot open " << path;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline std::string real_rig_text() { return read_text(real_rig_path()); }

inline std::size_t count_of(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t pos = text.find(needle); pos != std::string::npos; pos = text.find(needle, pos + 1)) ++n;
  return n;
}

// `text` with the one occurrence of `from` replaced by `to`; a test whose anchor is ambiguous or
// gone fails loudly instead of silently testing the unmodified file.
inline std::string replace_once(const std::string& text, const std::string& from, const std::string& to) {
  EXPECT_EQ(count_of(text, from), 1u) << "anchor \"" << from << "\" must occur exactly once";
  std::string out = text;
  const std::size_t pos = out.find(from);
  if (pos != std::string::npos) out.replace(pos, from.size(), to);
  return out;
}

// 1-based line of the one occurrence of `needle`.
inline int line_of(const std::string& text, const std::string& needle) {
  EXPECT_EQ(count_of(text, needle), 1u) << "\"" << needle << "\" must occur exactly once";
  const std::size_t pos = text.find(needle);
  if (pos == std::string::npos) return -1;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
}

// The message parse_rig_config(text, "rig.yaml") throws, or "" (and a failure) if it accepts it.
inline std::string parse_error(const std::string& text) {
  try {
    parse_rig_config(text, "rig.yaml");
  } catch (const RigConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "the rig text was accepted";
  return "";
}

// "rig.yaml:LINE: " for expected messages.
inline std::string at(int line) { return "rig.yaml:" + std::to_string(line) + ": "; }

}  // namespace armap::config::testing
