// The daemon under test as a child process, for --with-daemon: started with NOTIFY_SOCKET set (the
// replayer plays systemd's part, notify_socket.hpp), its stdout sent to stderr so the replayer's
// stdout stays its own (--json), stopped with SIGTERM, and never left behind: the destructor kills
// and reaps a daemon that is still running.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace armap::replay {

struct DaemonCommand {
  std::string program;            // a path
  std::vector<std::string> args;  // without argv[0]
  std::string notify_socket;      // NOTIFY_SOCKET for the child
};

class DaemonProcess {
 public:
  // fork + exec. Throws std::system_error when the program cannot be run (the exec's own errno,
  // reported back over a close-on-exec pipe, so "no such file" is an error here, not exit 127).
  explicit DaemonProcess(const DaemonCommand& command);
  ~DaemonProcess();
  DaemonProcess(const DaemonProcess&) = delete;
  DaemonProcess& operator=(const DaemonProcess&) = delete;

  pid_t pid() const { return pid_; }
  // The wait status once it has exited (reaped on the first call that sees it); never blocks.
  std::optional<int> poll_exit();
  void signal(int signal_number);
  // Waits at most `timeout` for it to exit.
  std::optional<int> wait_exit(std::chrono::milliseconds timeout);

 private:
  pid_t pid_ = -1;
  std::optional<int> status_;
};

// "exited with status 0", "was killed by signal 9 (Killed)".
std::string describe_wait_status(int status);
// True for a normal exit with status 0.
bool exited_cleanly(int status);

// `name` beside the running program (the build's tools/ folder, an installed bin/), else the
// first on PATH; empty when there is none.
std::string find_daemon_program(const std::string& name);

}  // namespace armap::replay
