// Runs a shell command the way a user would and captures what it printed, for the end-to-end
// tests of the command-line tools.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace armap::test {

struct CommandResult {
  int exit_code = -1;  // -1: did not exit normally (signal) or could not start
  std::string output;  // stdout, and stderr when asked for
};

// stdout and stderr together, or stdout alone (tshark warns on stderr when run as root).
inline CommandResult run_command(const std::string& command, bool with_stderr = true) {
  CommandResult r;
  FILE* p = ::popen((command + (with_stderr ? " 2>&1" : " 2>/dev/null")).c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  const int status = ::pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline bool have_tool(const std::string& name) { return run_command("command -v " + name).exit_code == 0; }

}  // namespace armap::test
