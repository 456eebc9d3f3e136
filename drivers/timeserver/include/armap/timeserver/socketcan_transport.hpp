// The rig's CAN bus: a SocketCAN raw socket bound to the rig's interface (time_server.can_interface).
//
// Receive filters (CAN_RAW_FILTER) pass the rig's five 11-bit ids only, so other traffic on the bus
// costs no wake-ups; error frames for bus-off, controller problems and restarts are passed too
// (CAN_RAW_ERR_FILTER) so the daemon sees a sick bus (the codec reports them as error-frame).
// Frames this socket sends do not come back to it (CAN_RAW_RECV_OWN_MSGS is left off); other
// sockets on the host, such as candump, still see them (CAN_RAW_LOOPBACK default).
#pragma once

#include <memory>
#include <string>

#include "armap/timeserver/can_transport.hpp"
#include "armap/timeserver/ts_frame_kind.hpp"

namespace armap::timeserver {

namespace detail {
class CanRecordSocket;
}

struct SocketCanOptions {
  std::string interface = "can0";
  TsIds ids;                     // the receive filter
  bool filter_rig_ids = true;    // false: receive every frame on the bus (diagnostics)
  int receive_buffer_bytes = 0;  // SO_RCVBUF; 0 keeps the kernel default
};

class SocketCanTransport final : public CanTransport {
 public:
  // Throws std::system_error naming the step and the interface ("socket(PF_CAN, SOCK_RAW, CAN_RAW)",
  // "interface 'can0' not found", "bind"); EAFNOSUPPORT means the kernel has no CAN support.
  explicit SocketCanTransport(const SocketCanOptions& options);
  ~SocketCanTransport() override;

  CanSendStatus send(const struct can_frame& frame) override;
  std::size_t receive(std::span<ReceivedCanFrame> out) override;
  int poll_fd() const override;
  const CanTransportStats& stats() const override;
  const std::string& interface_name() const override { return interface_; }

 private:
  std::string interface_;
  std::unique_ptr<detail::CanRecordSocket> socket_;
};

}  // namespace armap::timeserver
