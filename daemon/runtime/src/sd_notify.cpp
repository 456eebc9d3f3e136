#include "armap/daemon/sd_notify.hpp"

#include <systemd/sd-daemon.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>

namespace armap::daemon {

Notifier::Notifier() {
  const char* socket = std::getenv("NOTIFY_SOCKET");
  enabled_ = socket != nullptr && *socket != '\0';
  std::uint64_t usec = 0;
  if (enabled_ && ::sd_watchdog_enabled(0, &usec) > 0 && usec > 0) {
    watchdog_interval_ = std::chrono::microseconds(static_cast<std::int64_t>(usec / 2));
  }
}

std::error_code Notifier::send(const std::string& state) const {
  if (!enabled_) return {};
  const int rc = ::sd_notify(0, state.c_str());
  return rc < 0 ? std::error_code(-rc, std::system_category()) : std::error_code();
}

std::error_code Notifier::ready() const { return send("READY=1"); }

std::error_code Notifier::stopping() const { return send("STOPPING=1"); }

std::error_code Notifier::watchdog() const { return send("WATCHDOG=1"); }

std::error_code Notifier::status(std::string_view text) const {
  // A newline would start a second assignment in the datagram (sd_notify(3)).
  std::string line(text);
  std::replace(line.begin(), line.end(), '\n', ' ');
  return send("STATUS=" + line);
}

}  // namespace armap::daemon
