// The CAN bus on a machine without one: a UNIX datagram socket whose every datagram is exactly one
// `struct can_frame` (16 bytes, the host's layout, as CAN_RAW reads and writes them). Used by the
// replayer and the simulator to play the time server, and by tests; the daemon's code above the
// socket is the one it runs on SocketCAN. Receive stamps come from the kernel (SO_TIMESTAMPNS) as
// on CAN. Datagrams of any other size are dropped and counted (rejected_records), never delivered.
//
// Addresses are file-system paths, or Linux abstract names written with a leading '@'. The socket
// binds its own address (removing a stale socket file first) and sends to the peer's address on
// every send, so either side may start first; while the peer is absent send() reports kWouldBlock.
// A receiver holds at most net.unix.max_dgram_qlen datagrams (10 by default); a sender that runs
// ahead of its reader sees kWouldBlock, never a silent drop (tested), so a replayer must retry.
#pragma once

#include <memory>
#include <string>

#include "armap/timeserver/can_transport.hpp"

namespace armap::timeserver {

namespace detail {
class CanRecordSocket;
}

struct UnixCanOptions {
  std::string local_address;            // bound; the peer sends here
  std::string peer_address;             // where send() goes; may be empty for a receive-only end
  std::string interface_name = "can0";  // what frames from here are logged as in can.log
  int receive_buffer_bytes = 0;         // SO_RCVBUF; 0 keeps the kernel default
};

class UnixCanTransport final : public CanTransport {
 public:
  // Throws std::system_error naming the step and the address (also for an address longer than
  // sun_path).
  explicit UnixCanTransport(const UnixCanOptions& options);
  ~UnixCanTransport() override;  // removes its socket file

  CanSendStatus send(const struct can_frame& frame) override;
  std::size_t receive(std::span<ReceivedCanFrame> out) override;
  int poll_fd() const override;
  const CanTransportStats& stats() const override;
  const std::string& interface_name() const override { return options_.interface_name; }
  const std::string& local_address() const { return options_.local_address; }

 private:
  UnixCanOptions options_;
  std::unique_ptr<detail::CanRecordSocket> socket_;
  std::string peer_sockaddr_;  // the encoded sockaddr_un bytes, built once
};

}  // namespace armap::timeserver
