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

// Runs a shell line as it is and captures its stdout.
inline CommandResult run_shell(const std::string& line) {
  CommandResult r;
  FILE* p = ::popen(line.c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  const int status = ::pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// stdout and stderr together, or stdout alone (tshark warns on stderr when run as root).
inline CommandResult run_command(const std::string& command, bool with_stderr = true) {
  return run_shell(command + (with_stderr ? " 2>&1" : " 2>/dev/null"));
}

inline bool have_tool(const std::string& name) { return run_command("command -v " + name).exit_code == 0; }

struct SplitResult {
  int exit_code = -1;  // as CommandResult
  std::string out, err;  // stdout and stderr, apart
};

// stdout and stderr apart, for checking which stream a tool writes what on (stderr goes through a
// file beside `scratch`, which must be a writable folder).
inline SplitResult run_command_split(const std::string& command, const std::string& scratch) {
  const std::string err_path = scratch + "/.stderr";
  const CommandResult r = run_shell(command + " 2>" + err_path);
  SplitResult s;
  s.exit_code = r.exit_code;
  s.out = r.output;
  if (FILE* f = std::fopen(err_path.c_str(), "rb")) {
    std::array<char, 4096> buf{};
    std::size_t n = 0;
    while ((n = std::fread(buf.data(), 1, buf.size(), f)) > 0) s.err.append(buf.data(), n);
    std::fclose(f);
  }
  std::remove(err_path.c_str());
  return s;
}

}  // namespace armap::test
