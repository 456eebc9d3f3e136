// The systemd notify protocol (sd_notify(3)) for a Type=notify service: READY=1 once the sensors
// are open, WATCHDOG=1 every watchdog_interval() while the pipeline makes progress
// (WatchdogGate), STOPPING=1 on SIGTERM, STATUS= for `systemctl status`. Sent through libsystemd's
// sd_notify, the protocol's reference implementation (socket path or abstract '@' name,
// WATCHDOG_PID), which every systemd host has. Every call is a no-op when NOTIFY_SOCKET is unset,
// so the same binary runs from a shell.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>

namespace armap::daemon {

class Notifier {
 public:
  // Reads NOTIFY_SOCKET, WATCHDOG_USEC and WATCHDOG_PID once.
  Notifier();

  // NOTIFY_SOCKET was set: a service manager listens.
  bool enabled() const noexcept { return enabled_; }

  // Each returns the error of sending (the manager's socket gone, say), empty when sent or when
  // there is no manager. Thread-safe: each call sends one datagram on its own socket.
  std::error_code ready() const;
  std::error_code stopping() const;
  std::error_code status(std::string_view text) const;  // newlines become spaces: one assignment
  std::error_code watchdog() const;

  // Half of WATCHDOG_USEC, as sd_watchdog_enabled(3) advises; nullopt when the manager asked for
  // no watchdog (WATCHDOG_USEC unset, or WATCHDOG_PID names another process) or there is none.
  std::optional<std::chrono::microseconds> watchdog_interval() const noexcept { return watchdog_interval_; }

 private:
  std::error_code send(const std::string& state) const;

  bool enabled_ = false;
  std::optional<std::chrono::microseconds> watchdog_interval_;
};

}  // namespace armap::daemon
