#include "armap/replay/notify_socket.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <system_error>

namespace armap::replay {

std::vector<std::string> parse_notify_message(std::string_view datagram) {
  std::vector<std::string> out;
  while (!datagram.empty()) {
    const std::size_t nl = datagram.find('\n');
    const std::string_view line = datagram.substr(0, nl);
    if (!line.empty()) out.emplace_back(line);
    if (nl == std::string_view::npos) break;
    datagram.remove_prefix(nl + 1);
  }
  return out;
}

NotifySocket::NotifySocket(std::string address) : address_(std::move(address)) {
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  if (address_.empty() || address_.size() >= sizeof a.sun_path) {
    throw std::system_error(ENAMETOOLONG, std::generic_category(), "notify socket '" + address_ + "'");
  }
  std::memcpy(a.sun_path, address_.data(), address_.size());
  socklen_t len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + address_.size());
  if (address_[0] == '@') {
    a.sun_path[0] = '\0';  // abstract: no file, gone with the socket
  } else {
    ++len;
    ::unlink(address_.c_str());
  }
  fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd_ < 0) throw std::system_error(errno, std::generic_category(), "notify socket");
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), len) != 0) {
    const int e = errno;
    ::close(fd_);
    throw std::system_error(e, std::generic_category(), "binding the notify socket " + address_);
  }
}

NotifySocket::~NotifySocket() {
  ::close(fd_);
  if (!address_.empty() && address_[0] != '@') ::unlink(address_.c_str());
}

std::vector<std::string> NotifySocket::receive() {
  std::vector<std::string> out;
  std::array<char, 4096> buf{};
  alignas(cmsghdr) std::array<char, CMSG_SPACE(sizeof(int) * 16)> control{};
  for (;;) {
    iovec iov{buf.data(), buf.size()};
    msghdr m{};
    m.msg_iov = &iov;
    m.msg_iovlen = 1;
    m.msg_control = control.data();
    m.msg_controllen = control.size();
    const ssize_t n = ::recvmsg(fd_, &m, MSG_CMSG_CLOEXEC);
    if (n < 0) {
      if (errno == EINTR) continue;
      return out;  // EAGAIN: nothing more waiting
    }
    for (cmsghdr* c = CMSG_FIRSTHDR(&m); c != nullptr; c = CMSG_NXTHDR(&m, c)) {
      if (c->cmsg_level != SOL_SOCKET || c->cmsg_type != SCM_RIGHTS) continue;
      const std::size_t fds = (c->cmsg_len - CMSG_LEN(0)) / sizeof(int);
      for (std::size_t i = 0; i < fds; ++i) {
        int fd = -1;
        std::memcpy(&fd, CMSG_DATA(c) + i * sizeof(int), sizeof fd);
        ::close(fd);
      }
    }
    for (std::string& a : parse_notify_message(std::string_view(buf.data(), static_cast<std::size_t>(n)))) {
      if (a.rfind("STATUS=", 0) == 0) last_status_ = a.substr(7);
      seen_.insert(a);
      out.push_back(std::move(a));
    }
  }
}

}  // namespace armap::replay
