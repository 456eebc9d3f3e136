#include "armap/tools/build_version.hpp"

namespace armap::tools {

std::string version_line(std::string_view tool) {
  std::string line = std::string(tool) + " " + project_version();
  const std::string describe = git_describe();
  if (describe.empty()) return line + " (no git information)";
  return line + " (git " + describe + (git_dirty() ? ", dirty)" : ")");
}

}  // namespace armap::tools
