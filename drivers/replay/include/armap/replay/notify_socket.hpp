// The systemd side of sd_notify, for --with-daemon: the replayer starts armapd with NOTIFY_SOCKET
// naming this AF_UNIX datagram socket and reads what the daemon says there, as systemd would for
// a Type=notify unit ("READY=1" when its sensors are configured, "STOPPING=1" on the way out,
// STATUS=, WATCHDOG=1, ...). A message is newline-separated VAR=VALUE assignments; file
// descriptors passed along (FDSTORE=1) are closed, as nothing here keeps them.
#pragma once

#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace armap::replay {

// "READY=1\nSTATUS=up\n" -> {"READY=1", "STATUS=up"}; empty lines dropped.
std::vector<std::string> parse_notify_message(std::string_view datagram);

class NotifySocket {
 public:
  // Binds a file-system path (a stale socket file there is replaced) or an abstract name written
  // with a leading '@'. Throws std::system_error naming it.
  explicit NotifySocket(std::string address);
  ~NotifySocket();  // removes the socket file
  NotifySocket(const NotifySocket&) = delete;
  NotifySocket& operator=(const NotifySocket&) = delete;

  int fd() const { return fd_; }
  // The value for NOTIFY_SOCKET.
  const std::string& address() const { return address_; }

  // Reads every message waiting (never blocks); returns their assignments in arrival order.
  std::vector<std::string> receive();
  // Whether an assignment (e.g. "READY=1") has been received so far.
  bool seen(const std::string& assignment) const { return seen_.count(assignment) != 0; }
  // The latest STATUS= text, for messages about a daemon that failed.
  const std::string& last_status() const { return last_status_; }

 private:
  std::string address_;
  int fd_ = -1;
  std::set<std::string> seen_;
  std::string last_status_;
};

}  // namespace armap::replay
