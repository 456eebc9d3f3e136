#include "armap/replay/lidar_sender.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

namespace armap::replay {

namespace {

sockaddr_in to_sockaddr(const io::UdpEndpoint& e) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(e.port);
  std::memcpy(&a.sin_addr.s_addr, e.ip.data(), 4);  // network order, as the dotted quad reads
  return a;
}

// A second or more of two lidars at max speed fits, so bursts never wait on the socket.
constexpr int kSendBufferBytes = 4 << 20;

}  // namespace

LidarSender::LidarSender(const LidarRoutes& routes) : routes_(routes.sockets()) {
  for (const LidarSocketRoute& r : routes_) {
    const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    const std::string what = r.label + " from " + io::format_endpoint(r.src);
    if (fd < 0) throw std::system_error(errno, std::generic_category(), "socket for " + what);
    fds_.push_back(fd);
    const int one = 1;
    ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    ::setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &kSendBufferBytes, sizeof kSendBufferBytes);
    const sockaddr_in local = to_sockaddr(r.src);
    if (::bind(fd, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0) {
      throw std::system_error(errno, std::generic_category(), "bind " + what);
    }
    const sockaddr_in peer = to_sockaddr(r.dst);
    const auto* p = reinterpret_cast<const std::uint8_t*>(&peer);
    to_.emplace_back(p, p + sizeof peer);
    stats_.emplace_back();
  }
}

LidarSender::~LidarSender() {
  for (const int fd : fds_) ::close(fd);
}

int LidarSender::send(std::size_t route, std::span<const std::uint8_t> payload) {
  const std::vector<std::uint8_t>& to = to_[route];
  for (;;) {
    const ssize_t n = ::sendto(fds_[route], payload.data(), payload.size(), 0,
                               reinterpret_cast<const sockaddr*>(to.data()), static_cast<socklen_t>(to.size()));
    if (n >= 0) break;
    if (errno != EINTR) return errno;
  }
  ++stats_[route].datagrams;
  stats_[route].bytes += payload.size();
  return 0;
}

}  // namespace armap::replay
