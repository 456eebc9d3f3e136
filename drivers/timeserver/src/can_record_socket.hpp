// The part both CAN transports share: a non-blocking datagram-style socket whose records are
// `struct can_frame`, received in batches (recvmmsg) with their kernel stamps (SO_TIMESTAMPNS) and
// the kernel's drop counter (SO_RXQ_OVFL). CAN_RAW and AF_UNIX SOCK_DGRAM both deliver one record
// per datagram, so one receive path serves both and the bytes above it cannot differ.
#pragma once

#include <linux/can.h>
#include <sys/socket.h>

#include <array>
#include <cstdint>
#include <span>
#include <string>

#include "armap/timeserver/can_transport.hpp"

namespace armap::timeserver::detail {

class CanRecordSocket {
 public:
  // Takes ownership of a non-blocking fd; turns on SO_TIMESTAMPNS and SO_RXQ_OVFL (throws
  // std::system_error naming `what` when the kernel refuses the first).
  CanRecordSocket(int fd, const std::string& what);
  ~CanRecordSocket();
  CanRecordSocket(const CanRecordSocket&) = delete;
  CanRecordSocket& operator=(const CanRecordSocket&) = delete;

  int fd() const { return fd_; }
  // `to` may be null for a socket bound to one destination (CAN_RAW).
  CanSendStatus send(const struct can_frame& frame, const sockaddr* to, socklen_t to_len);
  std::size_t receive(std::span<ReceivedCanFrame> out);
  const CanTransportStats& stats() const { return stats_; }

 private:
  static constexpr std::size_t kBatch = 32;
  // One byte more than a record so an oversized datagram shows as msg_len > sizeof(can_frame)
  // (MSG_TRUNC also tells).
  static constexpr std::size_t kSlotBytes = sizeof(struct can_frame) + 1;
  static constexpr std::size_t kControlBytes =
      CMSG_SPACE(sizeof(struct timespec)) + CMSG_SPACE(sizeof(std::uint32_t)) + 64;

  void prepare_batch(std::size_t n);

  int fd_ = -1;
  CanTransportStats stats_;
  std::uint32_t last_drop_counter_ = 0;
  bool have_drop_counter_ = false;
  std::array<std::array<std::uint8_t, kSlotBytes>, kBatch> slots_{};
  // cmsghdr must be aligned (CMSG_FIRSTHDR hands out the buffer start); UBSan caught the unaligned
  // first version. alignas on the element also pads its size, so every element is aligned.
  struct alignas(cmsghdr) ControlBuffer {
    std::uint8_t bytes[kControlBytes];
  };
  std::array<ControlBuffer, kBatch> control_{};
  std::array<iovec, kBatch> iov_{};
  std::array<mmsghdr, kBatch> msgs_{};
};

}  // namespace armap::timeserver::detail
