// Runs a program with its stdout and stderr on a pseudo-terminal, as in an interactive shell, and
// returns what it wrote there: for the tests of what tools draw on a terminal (progress bars).
#pragma once

#include <poll.h>
#include <pty.h>
#include <sys/ioctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <string>
#include <vector>

namespace armap::test {

struct PtyResult {
  int exit_code = -1;  // -1: did not exit normally or could not start
  std::string output;  // everything written to the terminal (stdout and stderr), control bytes and all
};

// argv[0] is the program's path; the terminal is `columns` wide. stdin is /dev/null.
inline PtyResult run_on_pty(const std::vector<std::string>& argv, unsigned short columns = 100) {
  PtyResult r;
  int master = -1;
  winsize ws{};
  ws.ws_col = columns;
  ws.ws_row = 40;
  const pid_t pid = ::forkpty(&master, nullptr, nullptr, &ws);
  if (pid < 0) return r;
  if (pid == 0) {
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  std::array<char, 4096> buf{};
  for (;;) {
    pollfd p{master, POLLIN, 0};
    const int ready = ::poll(&p, 1, 1000);
    if (ready < 0 && errno == EINTR) continue;
    if (ready < 0) break;
    if (ready == 0) continue;  // nothing yet; the test's timeout bounds a program that hangs
    const ssize_t n = ::read(master, buf.data(), buf.size());
    if (n > 0) {
      r.output.append(buf.data(), static_cast<std::size_t>(n));
      continue;
    }
    if (n == 0 || (n < 0 && errno != EINTR && errno != EAGAIN)) break;  // EIO once the child has exited
  }
  ::close(master);
  int status = 0;
  if (::waitpid(pid, &status, 0) == pid && WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  return r;
}

}  // namespace armap::test
