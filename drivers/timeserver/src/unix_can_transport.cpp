#include "armap/timeserver/unix_can_transport.hpp"

#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstring>
#include <system_error>

#include "can_record_socket.hpp"

namespace armap::timeserver {
namespace {

bool is_abstract(const std::string& address) { return !address.empty() && address[0] == '@'; }

// sockaddr_un bytes for `address`; an abstract name's '@' becomes the leading NUL and the length
// covers exactly the name (abstract names are not NUL-terminated).
std::string encode_sockaddr(const std::string& address, const std::string& who) {
  sockaddr_un sun{};
  sun.sun_family = AF_UNIX;
  if (address.empty() || address.size() >= sizeof sun.sun_path) {
    throw std::system_error(ENAMETOOLONG, std::generic_category(),
                            who + ": address '" + address + "' is empty or longer than sun_path (" +
                                std::to_string(sizeof sun.sun_path - 1) + " bytes)");
  }
  std::memcpy(sun.sun_path, address.data(), address.size());
  if (is_abstract(address)) sun.sun_path[0] = '\0';
  const std::size_t len = offsetof(sockaddr_un, sun_path) + address.size() + (is_abstract(address) ? 0 : 1);
  return std::string(reinterpret_cast<const char*>(&sun), len);
}

}  // namespace

UnixCanTransport::UnixCanTransport(const UnixCanOptions& options) : options_(options) {
  const std::string who = "UNIX CAN socket '" + options_.local_address + "'";
  const std::string local = encode_sockaddr(options_.local_address, who);
  if (!options_.peer_address.empty()) peer_sockaddr_ = encode_sockaddr(options_.peer_address, who);
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) throw std::system_error(errno, std::generic_category(), who + ": socket(AF_UNIX, SOCK_DGRAM)");
  if (!is_abstract(options_.local_address)) {
    // A socket file left by a process that died keeps the name taken; only ever remove a socket.
    struct stat st {};
    if (::lstat(options_.local_address.c_str(), &st) == 0 && S_ISSOCK(st.st_mode)) {
      ::unlink(options_.local_address.c_str());
    }
  }
  if (options_.receive_buffer_bytes > 0 && setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &options_.receive_buffer_bytes,
                                                      sizeof options_.receive_buffer_bytes) != 0) {
    const int e = errno;
    ::close(fd);
    throw std::system_error(e, std::generic_category(), who + ": setsockopt(SO_RCVBUF)");
  }
  if (::bind(fd, reinterpret_cast<const sockaddr*>(local.data()), static_cast<socklen_t>(local.size())) != 0) {
    const int e = errno;
    ::close(fd);
    throw std::system_error(e, std::generic_category(), who + ": bind");
  }
  try {
    socket_ = std::make_unique<detail::CanRecordSocket>(fd, who);  // closes fd if it throws
  } catch (...) {
    if (!is_abstract(options_.local_address)) ::unlink(options_.local_address.c_str());
    throw;
  }
}

UnixCanTransport::~UnixCanTransport() {
  socket_.reset();
  if (!is_abstract(options_.local_address)) ::unlink(options_.local_address.c_str());
}

CanSendStatus UnixCanTransport::send(const struct can_frame& frame) {
  if (peer_sockaddr_.empty()) return socket_->send(frame, nullptr, 0);  // fails: ENOTCONN / EDESTADDRREQ
  return socket_->send(frame, reinterpret_cast<const sockaddr*>(peer_sockaddr_.data()),
                       static_cast<socklen_t>(peer_sockaddr_.size()));
}

std::size_t UnixCanTransport::receive(std::span<ReceivedCanFrame> out) { return socket_->receive(out); }

int UnixCanTransport::poll_fd() const { return socket_->fd(); }

const CanTransportStats& UnixCanTransport::stats() const { return socket_->stats(); }

}  // namespace armap::timeserver
