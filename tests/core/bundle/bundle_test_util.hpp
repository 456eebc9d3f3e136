// Helpers the bundle tests share: the repository's rig file as text, and whole files as bytes.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace armap::bundle::test {

inline std::string file_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// firmware_config/rig.yaml of the source tree (ARMAP_SOURCE_DIR is set by armap_test).
inline std::string rig_text() {
  const char* src = std::getenv("ARMAP_SOURCE_DIR");
  return file_text(std::filesystem::path(src ? src : ".") / "firmware_config" / "rig.yaml");
}

}  // namespace armap::bundle::test
