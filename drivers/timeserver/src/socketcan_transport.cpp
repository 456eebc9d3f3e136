#include "armap/timeserver/socketcan_transport.hpp"

#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>
#include <vector>

#include "can_record_socket.hpp"

namespace armap::timeserver {
namespace {

[[noreturn]] void fail(int fd, int e, const std::string& what) {
  if (fd >= 0) ::close(fd);
  throw std::system_error(e, std::generic_category(), what);
}

}  // namespace

SocketCanTransport::SocketCanTransport(const SocketCanOptions& options) : interface_(options.interface) {
  const std::string who = "SocketCAN '" + interface_ + "'";
  if (interface_.empty() || interface_.size() >= IFNAMSIZ) fail(-1, EINVAL, who + ": interface name length");
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) fail(-1, errno, who + ": socket(PF_CAN, SOCK_RAW, CAN_RAW)");
  const unsigned index = if_nametoindex(interface_.c_str());
  if (index == 0) fail(fd, errno, who + ": interface not found (if_nametoindex)");

  if (options.filter_rig_ids) {
    // Match the 11-bit id of a standard frame (CAN_EFF_FLAG in the mask keeps 29-bit ids with the
    // same low bits out). CAN_RTR_FLAG is not in the mask: a remote frame with a rig id gets
    // through so the codec counts it as malformed rather than the kernel hiding it.
    const TsIds& ids = options.ids;
    std::vector<can_filter> filters;
    for (const std::uint16_t id : {ids.pps, ids.imu_pulse, ids.cam_fired, ids.status, ids.cam_trigger}) {
      filters.push_back(can_filter{id, CAN_SFF_MASK | CAN_EFF_FLAG});
    }
    if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                   static_cast<socklen_t>(filters.size() * sizeof(can_filter))) != 0) {
      fail(fd, errno, who + ": setsockopt(CAN_RAW_FILTER)");
    }
  }
  const can_err_mask_t err_mask = CAN_ERR_TX_TIMEOUT | CAN_ERR_CRTL | CAN_ERR_BUSOFF | CAN_ERR_RESTARTED;
  if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) != 0) {
    fail(fd, errno, who + ": setsockopt(CAN_RAW_ERR_FILTER)");
  }
  if (options.receive_buffer_bytes > 0 &&
      setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &options.receive_buffer_bytes, sizeof options.receive_buffer_bytes) != 0) {
    fail(fd, errno, who + ": setsockopt(SO_RCVBUF)");
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) fail(fd, errno, who + ": bind");
  socket_ = std::make_unique<detail::CanRecordSocket>(fd, who);
}

SocketCanTransport::~SocketCanTransport() = default;

CanSendStatus SocketCanTransport::send(const struct can_frame& frame) { return socket_->send(frame, nullptr, 0); }

std::size_t SocketCanTransport::receive(std::span<ReceivedCanFrame> out) { return socket_->receive(out); }

int SocketCanTransport::poll_fd() const { return socket_->fd(); }

const CanTransportStats& SocketCanTransport::stats() const { return socket_->stats(); }

}  // namespace armap::timeserver
