#include "armap/net/udp_source.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>

#include "armap/net/net_error.hpp"

namespace armap::net {

namespace {

// Room for SCM_TIMESTAMPNS (32 bytes with its header), SO_RXQ_OVFL (24) and IP_PKTINFO (32).
constexpr std::size_t kControlBytes = 128;

io::UdpEndpoint endpoint_of(const sockaddr_in& sa) {
  io::UdpEndpoint ep;
  std::memcpy(ep.ip.data(), &sa.sin_addr.s_addr, 4);  // network order is dotted-quad order
  ep.port = ntohs(sa.sin_port);
  return ep;
}

sockaddr_in sockaddr_of(const io::Ipv4Address& ip, std::uint16_t port) {
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  std::memcpy(&sa.sin_addr.s_addr, ip.data(), 4);
  sa.sin_port = htons(port);
  return sa;
}

void enable(int fd, int level, int option, const char* name, const std::string& label) {
  const int one = 1;
  if (::setsockopt(fd, level, option, &one, sizeof one) != 0) {
    throw NetError(label + ": setsockopt(" + name + "): " + std::strerror(errno));
  }
}

std::string bind_error(const UdpBinding& b, int err) {
  std::string msg = b.label + ": bind " + io::format_endpoint({b.local_ip, b.port}) + ": " + std::strerror(err);
  if (err == EADDRNOTAVAIL) {
    msg +=
        " (no interface here has that address: is the lidar interface up and configured as in the rig "
        "file? On a desk or in tests bind to INADDR_ANY, BindAddress::kAny)";
  } else if (err == EADDRINUSE) {
    msg += " (another process holds the port: a second daemon, rs_driver or a replay?)";
  } else if (err == EACCES) {
    msg += " (ports below 1024 need CAP_NET_BIND_SERVICE)";
  }
  return msg;
}

HostNs realtime_now_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<HostNs>(ts.tv_sec) * kNsPerSecond + ts.tv_nsec;
}

}  // namespace

// recvmmsg's arguments for one call, allocated once. Control buffers are uint64 for cmsghdr's
// alignment.
struct UdpSource::Scratch {
  explicit Scratch(std::size_t n) : headers(n), iovecs(n), senders(n), control(n * kControlBytes / 8) {}
  std::vector<pollfd> polled;  // one per socket, for wait_readable()
  std::vector<mmsghdr> headers;
  std::vector<iovec> iovecs;
  std::vector<sockaddr_in> senders;
  std::vector<std::uint64_t> control;
  void* control_of(std::size_t i) { return control.data() + i * (kControlBytes / 8); }
};

UdpSource::UdpSource(std::vector<UdpBinding> bindings, UdpSourceOptions options)
    : bindings_(std::move(bindings)), options_(std::move(options)) {
  if (bindings_.empty()) throw NetError("UdpSource: no bindings");
  if (bindings_.size() >= kNoBinding) throw NetError("UdpSource: too many bindings");
  if (options_.recvmmsg_batch == 0) throw NetError("UdpSource: recvmmsg_batch must be > 0");
  scratch_ = std::make_unique<Scratch>(options_.recvmmsg_batch);
  try {
    for (auto& b : bindings_) {
      if (b.label.empty()) b.label = io::format_endpoint({b.local_ip, b.port});
      const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
      if (fd < 0) throw NetError(b.label + ": socket(AF_INET, SOCK_DGRAM): " + std::strerror(errno));
      fds_.push_back(fd);
      // A restarted daemon must rebind at once, not fail while the old socket lingers.
      enable(fd, SOL_SOCKET, SO_REUSEADDR, "SO_REUSEADDR", b.label);
      enable(fd, SOL_SOCKET, SO_TIMESTAMPNS, "SO_TIMESTAMPNS", b.label);
      enable(fd, SOL_SOCKET, SO_RXQ_OVFL, "SO_RXQ_OVFL", b.label);
      enable(fd, IPPROTO_IP, IP_PKTINFO, "IP_PKTINFO", b.label);
      ReceiveBufferReport report;
      if (options_.receive_buffer_bytes > 0) {
        try {
          report = set_receive_buffer(fd, options_.receive_buffer_bytes, options_.try_force_receive_buffer);
        } catch (const NetError& e) {
          throw NetError(b.label + ": " + e.what());
        }
        const std::string warning = receive_buffer_warning(b.label, report);
        if (!warning.empty()) {
          warnings_.push_back(warning);
          if (options_.warn) {
            options_.warn(warning);
          } else {
            std::fprintf(stderr, "armap net: warning: %s\n", warning.c_str());
          }
        }
      }
      rcvbuf_.push_back(report);
      const sockaddr_in local = sockaddr_of(b.local_ip, b.port);
      if (::bind(fd, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0)
        throw NetError(bind_error(b, errno));
      sockaddr_in bound{};
      socklen_t len = sizeof bound;
      if (::getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &len) != 0) {
        throw NetError(b.label + ": getsockname: " + std::strerror(errno));
      }
      local_.push_back(endpoint_of(bound));
    }
  } catch (...) {
    for (const int fd : fds_) ::close(fd);
    throw;
  }
  stats_.resize(bindings_.size());
  for (const int fd : fds_) scratch_->polled.push_back({fd, POLLIN, 0});
}

UdpSource::~UdpSource() {
  for (const int fd : fds_) ::close(fd);
}

std::size_t UdpSource::next(DatagramBatch& batch) {
  batch.clear();
  const std::size_t n = fds_.size();
  for (std::size_t k = 0; k < n && !batch.full(); ++k) receive_from((first_socket_ + k) % n, batch);
  first_socket_ = (first_socket_ + 1) % n;
  return batch.size();
}

std::size_t UdpSource::receive_from(std::size_t socket, DatagramBatch& batch) {
  Scratch& s = *scratch_;
  const std::size_t want = std::min(batch.free_slots(), s.headers.size());
  for (std::size_t j = 0; j < want; ++j) {
    s.iovecs[j] = {batch.slot_data(j), batch.slot_bytes()};
    msghdr& h = s.headers[j].msg_hdr;
    h = {};
    h.msg_name = &s.senders[j];
    h.msg_namelen = sizeof(sockaddr_in);
    h.msg_iov = &s.iovecs[j];
    h.msg_iovlen = 1;
    h.msg_control = s.control_of(j);
    h.msg_controllen = kControlBytes;
    s.headers[j].msg_len = 0;
  }
  // MSG_TRUNC: msg_len is the datagram's real length even when the slot was too small.
  const int got =
      ::recvmmsg(fds_[socket], s.headers.data(), static_cast<unsigned>(want), MSG_DONTWAIT | MSG_TRUNC, nullptr);
  SocketStats& st = stats_[socket];
  if (got < 0) {
    if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
      ++st.receive_errors;
      st.last_errno = errno;
    }
    return 0;
  }
  const auto count = static_cast<std::size_t>(got);
  for (std::size_t j = 0; j < count; ++j) {
    const msghdr& h = s.headers[j].msg_hdr;
    Datagram& d = batch.slot(j);
    d.wire_size = s.headers[j].msg_len;
    d.size = static_cast<std::uint32_t>(std::min<std::size_t>(d.wire_size, batch.slot_bytes()));
    d.src = endpoint_of(s.senders[j]);
    d.dst = local_[socket];
    d.binding = static_cast<std::uint16_t>(socket);
    bool stamped = false;
    for (cmsghdr* c = CMSG_FIRSTHDR(&h); c != nullptr; c = CMSG_NXTHDR(const_cast<msghdr*>(&h), c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
        timespec ts{};
        std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
        d.host_ns = static_cast<HostNs>(ts.tv_sec) * kNsPerSecond + ts.tv_nsec;
        stamped = true;
      } else if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t drops = 0;
        std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
        st.kernel_drops = drops;
      } else if (c->cmsg_level == IPPROTO_IP && c->cmsg_type == IP_PKTINFO) {
        in_pktinfo info{};
        std::memcpy(&info, CMSG_DATA(c), sizeof info);
        std::memcpy(d.dst.ip.data(), &info.ipi_addr.s_addr, 4);
      }
    }
    if (!stamped) {
      d.host_ns = realtime_now_ns();
      ++st.missing_timestamps;
    }
    ++st.datagrams;
    st.bytes += d.size;
    if (d.truncated()) ++st.truncated;
  }
  batch.commit(count);
  return count;
}

bool UdpSource::wait_readable(int timeout_ms) {
  auto& polled = scratch_->polled;
  for (auto& p : polled) p.revents = 0;
  return ::poll(polled.data(), polled.size(), timeout_ms) > 0;
}

}  // namespace armap::net
