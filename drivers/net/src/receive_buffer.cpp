#include "armap/net/receive_buffer.hpp"

#include <sys/socket.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstring>
#include <fstream>

#include "armap/net/net_error.hpp"

namespace armap::net {

ReceiveBufferReport set_receive_buffer(int fd, std::int64_t requested_bytes, bool try_force) {
  ReceiveBufferReport report;
  report.requested_bytes = requested_bytes;
  // setsockopt takes an int; the kernel caps at INT_MAX / 2 anyway (it doubles the value).
  const int value = static_cast<int>(std::min<std::int64_t>(requested_bytes, INT_MAX / 2));
  if (try_force && ::setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &value, sizeof value) == 0) {
    report.forced = true;
  } else if (::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &value, sizeof value) != 0) {
    throw NetError(std::string("setsockopt(SO_RCVBUF, ") + std::to_string(value) + "): " + std::strerror(errno));
  }
  int effective = 0;
  socklen_t len = sizeof effective;
  if (::getsockopt(fd, SOL_SOCKET, SO_RCVBUF, &effective, &len) != 0) {
    throw NetError(std::string("getsockopt(SO_RCVBUF): ") + std::strerror(errno));
  }
  report.kernel_bytes = effective;
  return report;
}

std::optional<std::int64_t> read_rmem_max() {
  std::ifstream in("/proc/sys/net/core/rmem_max");
  std::int64_t value = 0;
  if (in >> value) return value;
  return std::nullopt;
}

std::string receive_buffer_warning(const std::string& socket_label, const ReceiveBufferReport& report) {
  if (!report.short_of_request()) return {};
  const auto rmem_max = read_rmem_max();
  std::string msg = socket_label + ": UDP receive buffer is " + std::to_string(report.kernel_bytes / 2) + " bytes, " +
                    std::to_string(report.requested_bytes) +
                    " requested (daemon.udp_receive_buffer_bytes): the kernel capped it at net.core.rmem_max";
  if (rmem_max) msg += " = " + std::to_string(*rmem_max);
  msg += "; lidar bursts may be dropped. Raise it with: sysctl -w net.core.rmem_max=" +
         std::to_string(report.requested_bytes) +
         " (persist in /etc/sysctl.d/), or give the daemon CAP_NET_ADMIN so SO_RCVBUFFORCE applies";
  return msg;
}

}  // namespace armap::net
