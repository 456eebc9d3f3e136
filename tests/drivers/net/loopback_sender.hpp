// A UDP sender on 127.0.0.1 for the UdpSource tests: bursts of datagrams with sendmmsg, as fast
// as the kernel takes them, each carrying its sequence number so order and loss can be checked.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sched.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <ctime>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "armap/types/time.hpp"
#include "armap/io/udp_frame.hpp"

namespace armap::net::test {

inline HostNs realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<HostNs>(ts.tv_sec) * kNsPerSecond + ts.tv_nsec;
}

// Payload `size` bytes: sequence number (u32 little-endian) then a pattern derived from it, so a
// reordered, duplicated or corrupted datagram is visible byte for byte.
inline std::vector<std::uint8_t> numbered_payload(std::uint32_t seq, std::size_t size) {
  std::vector<std::uint8_t> p(size);
  for (std::size_t i = 0; i < size; ++i) {
    p[i] = i < 4 ? static_cast<std::uint8_t>(seq >> (8 * i)) : static_cast<std::uint8_t>(seq * 31 + i);
  }
  return p;
}

inline std::uint32_t sequence_of(std::span<const std::uint8_t> payload) {
  std::uint32_t seq = 0;
  for (std::size_t i = 0; i < 4 && i < payload.size(); ++i) seq |= std::uint32_t{payload[i]} << (8 * i);
  return seq;
}

class LoopbackSender {
 public:
  // Binds 127.0.0.1 on an ephemeral port (or `port`), so every test has its own sender address.
  explicit LoopbackSender(std::uint16_t port = 0) {
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
    sockaddr_in sa = loopback(port);
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&sa), sizeof sa) != 0) {
      throw std::runtime_error(std::string("bind: ") + std::strerror(errno));
    }
    socklen_t len = sizeof sa;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&sa), &len);
    port_ = ntohs(sa.sin_port);
    // A big send buffer so a burst is limited by the receiver, not by us.
    const int sndbuf = 8 << 20;
    ::setsockopt(fd_, SOL_SOCKET, SO_SNDBUFFORCE, &sndbuf, sizeof sndbuf);
  }
  ~LoopbackSender() { ::close(fd_); }
  LoopbackSender(const LoopbackSender&) = delete;
  LoopbackSender& operator=(const LoopbackSender&) = delete;

  io::UdpEndpoint endpoint() const { return {{127, 0, 0, 1}, port_}; }

  // Sends all payloads to 127.0.0.1:port with sendmmsg, 64 per call; returns how many went out.
  // The calling thread is pinned to its current CPU for the burst: loopback delivers through the
  // sending CPU's backlog, so a sender migrated mid-burst on a loaded machine can have the two
  // CPUs' backlogs drained out of order. A lidar's datagrams arrive through one NIC queue, in
  // order; pinning gives the test that same single path.
  std::size_t send_burst(std::uint16_t port, const std::vector<std::vector<std::uint8_t>>& payloads) {
    cpu_set_t previous;
    const bool pinned = ::sched_getaffinity(0, sizeof previous, &previous) == 0 && pin_to_current_cpu();
    const std::size_t sent = send_all(port, payloads);
    if (pinned) ::sched_setaffinity(0, sizeof previous, &previous);
    return sent;
  }

  void send_one(std::uint16_t port, const std::vector<std::uint8_t>& payload) { send_burst(port, {payload}); }

 private:
  static bool pin_to_current_cpu() {
    const int cpu = ::sched_getcpu();
    if (cpu < 0) return false;
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(cpu, &one);
    return ::sched_setaffinity(0, sizeof one, &one) == 0;
  }

  std::size_t send_all(std::uint16_t port, const std::vector<std::vector<std::uint8_t>>& payloads) {
    sockaddr_in dst = loopback(port);
    std::size_t sent = 0;
    while (sent < payloads.size()) {
      const std::size_t n = std::min<std::size_t>(64, payloads.size() - sent);
      std::vector<mmsghdr> msgs(n);
      std::vector<iovec> iov(n);
      for (std::size_t i = 0; i < n; ++i) {
        auto& p = payloads[sent + i];
        iov[i] = {const_cast<std::uint8_t*>(p.data()), p.size()};
        msgs[i] = {};
        msgs[i].msg_hdr.msg_name = &dst;
        msgs[i].msg_hdr.msg_namelen = sizeof dst;
        msgs[i].msg_hdr.msg_iov = &iov[i];
        msgs[i].msg_hdr.msg_iovlen = 1;
      }
      const int r = ::sendmmsg(fd_, msgs.data(), static_cast<unsigned>(n), 0);
      if (r < 0) {
        if (errno == EINTR) continue;
        throw std::runtime_error(std::string("sendmmsg: ") + std::strerror(errno));
      }
      sent += static_cast<std::size_t>(r);
    }
    return sent;
  }

  static sockaddr_in loopback(std::uint16_t port) {
    sockaddr_in sa{};
    sa.sin_family = AF_INET;
    sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    sa.sin_port = htons(port);
    return sa;
  }
  int fd_ = -1;
  std::uint16_t port_ = 0;
};

}  // namespace armap::net::test
