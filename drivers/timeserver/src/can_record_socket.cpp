#include "can_record_socket.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <system_error>

namespace armap::timeserver {

const char* to_string(CanSendStatus status) {
  switch (status) {
    case CanSendStatus::kSent:
      return "sent";
    case CanSendStatus::kWouldBlock:
      return "would-block";
    case CanSendStatus::kFailed:
      return "failed";
  }
  return "?";
}

namespace detail {
namespace {

HostNs realtime_now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<HostNs>(ts.tv_sec) * kNsPerSecond + ts.tv_nsec;
}

}  // namespace

CanRecordSocket::CanRecordSocket(int fd, const std::string& what) : fd_(fd) {
  const int on = 1;
  if (setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    throw std::system_error(e, std::generic_category(), what + ": setsockopt(SO_TIMESTAMPNS)");
  }
  // The drop counter is a diagnostic; a kernel without it still gives a working socket.
  (void)setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on);
}

CanRecordSocket::~CanRecordSocket() {
  if (fd_ >= 0) ::close(fd_);
}

CanSendStatus CanRecordSocket::send(const struct can_frame& frame, const sockaddr* to, socklen_t to_len) {
  const ssize_t n = ::sendto(fd_, &frame, sizeof frame, MSG_DONTWAIT | MSG_NOSIGNAL, to, to_len);
  if (n == static_cast<ssize_t>(sizeof frame)) {
    ++stats_.frames_sent;
    return CanSendStatus::kSent;
  }
  const int e = n < 0 ? errno : EMSGSIZE;
  stats_.last_errno = e;
  // CAN_RAW answers a full transmit queue with ENOBUFS; AF_UNIX with EAGAIN, and with
  // ECONNREFUSED/ENOENT while the peer has not bound its address yet.
  if (e == EAGAIN || e == EWOULDBLOCK || e == ENOBUFS || e == ECONNREFUSED || e == ENOENT) {
    ++stats_.sends_would_block;
    return CanSendStatus::kWouldBlock;
  }
  ++stats_.sends_failed;
  return CanSendStatus::kFailed;
}

void CanRecordSocket::prepare_batch(std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    iov_[i].iov_base = slots_[i].data();
    iov_[i].iov_len = kSlotBytes;
    msghdr& h = msgs_[i].msg_hdr;
    h = msghdr{};
    h.msg_iov = &iov_[i];
    h.msg_iovlen = 1;
    h.msg_control = control_[i].bytes;
    h.msg_controllen = kControlBytes;
    msgs_[i].msg_len = 0;
  }
}

std::size_t CanRecordSocket::receive(std::span<ReceivedCanFrame> out) {
  std::size_t filled = 0;
  while (filled < out.size()) {
    const std::size_t want = std::min(kBatch, out.size() - filled);
    prepare_batch(want);
    const int got = ::recvmmsg(fd_, msgs_.data(), static_cast<unsigned>(want), MSG_DONTWAIT, nullptr);
    if (got < 0) {
      if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
        ++stats_.receive_errors;
        stats_.last_errno = errno;
      }
      break;
    }
    HostNs fallback_ns = 0;
    for (int i = 0; i < got; ++i) {
      const msghdr& h = msgs_[static_cast<std::size_t>(i)].msg_hdr;
      HostNs stamp_ns = 0;
      bool stamped = false;
      for (cmsghdr* c = CMSG_FIRSTHDR(&h); c != nullptr; c = CMSG_NXTHDR(const_cast<msghdr*>(&h), c)) {
        if (c->cmsg_level != SOL_SOCKET) continue;
        if (c->cmsg_type == SCM_TIMESTAMPNS && c->cmsg_len >= CMSG_LEN(sizeof(timespec))) {
          timespec ts{};
          std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
          stamp_ns = static_cast<HostNs>(ts.tv_sec) * kNsPerSecond + ts.tv_nsec;
          stamped = true;
        } else if (c->cmsg_type == SO_RXQ_OVFL && c->cmsg_len >= CMSG_LEN(sizeof(std::uint32_t))) {
          std::uint32_t drops = 0;
          std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
          // The kernel reports a running total per socket; count what is new since last time.
          if (have_drop_counter_)
            stats_.kernel_drops += drops - last_drop_counter_;
          else
            stats_.kernel_drops += drops;
          last_drop_counter_ = drops;
          have_drop_counter_ = true;
        }
      }
      const unsigned len = msgs_[static_cast<std::size_t>(i)].msg_len;
      if (len != sizeof(struct can_frame) || (h.msg_flags & MSG_TRUNC) != 0) {
        ++stats_.rejected_records;
        continue;
      }
      if (!stamped) {
        if (fallback_ns == 0) fallback_ns = realtime_now_ns();
        stamp_ns = fallback_ns;
        ++stats_.missing_timestamps;
      }
      ReceivedCanFrame& r = out[filled++];
      std::memcpy(&r.frame, slots_[static_cast<std::size_t>(i)].data(), sizeof r.frame);
      r.host_ns = stamp_ns;
      ++stats_.frames_received;
    }
    if (static_cast<std::size_t>(got) < want) break;
  }
  return filled;
}

}  // namespace detail
}  // namespace armap::timeserver
