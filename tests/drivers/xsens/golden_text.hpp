// Reader for einride/xsens-go's golden text (testdata/N/output.golden, outputconfig.golden):
// blocks separated by blank lines; each block is a list of entries "Name:" followed by
// indented lines "  key:value" or "  value".
#pragma once

#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace armap::xsens::testing {

struct GoldenLine {
  std::string key;  // empty when the line is a bare value
  std::string value;
};

struct GoldenEntry {
  std::string name;  // "Acceleration(Float32)"
  std::vector<GoldenLine> lines;
};

using GoldenBlock = std::vector<GoldenEntry>;

inline bool is_key(const std::string& s) {
  if (s.empty() || !std::isalpha(static_cast<unsigned char>(s[0]))) return false;
  for (char c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c))) return false;
  }
  return true;
}

inline std::vector<GoldenBlock> read_golden(const std::string& path) {
  std::ifstream in(path);
  std::vector<GoldenBlock> blocks;
  std::string line;
  bool open = false;
  while (std::getline(in, line)) {
    if (line.empty()) {
      open = false;
      continue;
    }
    if (!open) {
      blocks.emplace_back();
      open = true;
    }
    if (line.rfind("  ", 0) == 0) {
      std::string body = line.substr(2);
      GoldenLine gl;
      const auto colon = body.find(':');
      if (colon != std::string::npos && is_key(body.substr(0, colon))) {
        gl.key = body.substr(0, colon);
        gl.value = body.substr(colon + 1);
      } else {
        gl.value = body;
      }
      blocks.back().back().lines.push_back(gl);
    } else {
      std::string name = line;
      if (!name.empty() && name.back() == ':') name.pop_back();
      blocks.back().push_back({name, {}});
    }
  }
  return blocks;
}

// "Acceleration(FP1220)" -> {"Acceleration", {"FP1220"}}; "EulerAngles(EastNorthUp,Float32)" ->
// {"EulerAngles", {"EastNorthUp", "Float32"}}.
inline std::pair<std::string, std::vector<std::string>> split_name(const std::string& name) {
  const auto open = name.find('(');
  if (open == std::string::npos) return {name, {}};
  std::vector<std::string> args;
  std::stringstream ss(name.substr(open + 1, name.size() - open - 2));
  std::string a;
  while (std::getline(ss, a, ',')) args.push_back(a);
  return {name.substr(0, open), args};
}

}  // namespace armap::xsens::testing
