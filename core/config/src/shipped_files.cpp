#include "armap/config/shipped_files.hpp"

#include <cstdlib>
#include <filesystem>
#include <system_error>

#ifndef ARMAP_SOURCE_RIG_PATH
#error "ARMAP_SOURCE_RIG_PATH must be defined by the build"
#endif
#ifndef ARMAP_BIN_TO_DATA_DIR
#error "ARMAP_BIN_TO_DATA_DIR must be defined by the build"
#endif

namespace armap::config {

namespace fs = std::filesystem;

std::string installed_data_dir() {
  std::error_code ec;
  // The kernel's own record of the executable: argv[0] may be a bare name found through PATH.
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec || exe.empty()) return {};
  const fs::path data = (exe.parent_path() / ARMAP_BIN_TO_DATA_DIR).lexically_normal();
  if (!fs::is_directory(data, ec)) return {};
  return data.string();
}

std::string shipped_file_path(const char* env_var, const std::string& relative, const std::string& source_tree_path) {
  if (const char* env = std::getenv(env_var); env != nullptr && *env != '\0') return env;
  if (const std::string installed = installed_data_dir(); !installed.empty()) {
    return (fs::path(installed) / relative).string();
  }
  return source_tree_path;
}

std::string default_rig_path() { return shipped_file_path("ARMAP_RIG", "rig.yaml", ARMAP_SOURCE_RIG_PATH); }

}  // namespace armap::config
