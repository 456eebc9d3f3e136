// A small command-line parser shared by the tools: "--key value" options, "--flag" switches,
// positional arguments, and an error for anything it was not asked about.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace armap::tools {

class CliArgs {
 public:
  CliArgs(int argc, char** argv, const char* usage) {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "-h" || a == "--help") {
        std::fputs(usage, stdout);
        std::exit(0);
      }
      args_.push_back(a);
    }
    used_.assign(args_.size(), false);
  }

  bool flag(const std::string& name) {
    for (std::size_t i = 0; i < args_.size(); ++i) {
      if (args_[i] == name) {
        used_[i] = true;
        return true;
      }
    }
    return false;
  }

  std::string value(const std::string& name, const std::string& fallback) {
    for (std::size_t i = 0; i < args_.size(); ++i) {
      if (args_[i] != name) continue;
      if (i + 1 >= args_.size()) throw std::runtime_error(name + " needs a value");
      used_[i] = used_[i + 1] = true;
      return args_[i + 1];
    }
    return fallback;
  }

  std::string required(const std::string& name) {
    const std::string v = value(name, "\x01");
    if (v == "\x01") throw std::runtime_error(name + " is required");
    return v;
  }

  double double_value(const std::string& name, double fallback) {
    const std::string v = value(name, "");
    if (v.empty()) return fallback;
    char* end = nullptr;
    const double d = std::strtod(v.c_str(), &end);
    if (end == v.c_str() || *end != '\0') throw std::runtime_error(name + ": expected a number, got '" + v + "'");
    return d;
  }

  unsigned long long unsigned_value(const std::string& name, unsigned long long fallback) {
    const std::string v = value(name, "");
    if (v.empty()) return fallback;
    char* end = nullptr;
    const unsigned long long u = std::strtoull(v.c_str(), &end, 10);
    if (end == v.c_str() || *end != '\0' || v[0] == '-') {
      throw std::runtime_error(name + ": expected a non-negative integer, got '" + v + "'");
    }
    return u;
  }

  // Arguments not starting with "--" that no option consumed, in order.
  std::vector<std::string> positional() {
    std::vector<std::string> out;
    for (std::size_t i = 0; i < args_.size(); ++i) {
      if (!used_[i] && args_[i].rfind("--", 0) != 0) {
        used_[i] = true;
        out.push_back(args_[i]);
      }
    }
    return out;
  }

  void reject_unknown() const {
    for (std::size_t i = 0; i < args_.size(); ++i) {
      if (!used_[i]) throw std::runtime_error("unknown argument '" + args_[i] + "'");
    }
  }

 private:
  std::vector<std::string> args_;
  std::vector<bool> used_;
};

}  // namespace armap::tools
