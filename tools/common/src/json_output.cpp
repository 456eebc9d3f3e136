#include "armap/tools/json_output.hpp"

#include <cstdio>
#include <stdexcept>

#include "armap/tools/build_version.hpp"

namespace armap::tools {

nlohmann::json json_document(const std::string& tool) { return {{"tool", tool}, {"version", version_line(tool)}}; }

void print_json(const nlohmann::json& document) {
  const std::string text = document.dump(2) + "\n";
  if (std::fwrite(text.data(), 1, text.size(), stdout) != text.size() || std::fflush(stdout) != 0) {
    throw std::runtime_error("cannot write the JSON document to stdout");
  }
}

}  // namespace armap::tools
