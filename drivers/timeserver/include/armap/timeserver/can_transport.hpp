// Where the time server's CAN frames come from and go to. One small interface, two sockets behind
// it: SocketCAN on the rig (socketcan_transport.hpp) and a UNIX datagram socket that carries the
// same `struct can_frame` records where there is no CAN (unix_can_transport.hpp: this build
// machine, replay, tests), so everything above the socket runs unchanged.
//
// Transports never interpret bytes (the codec does) and never block: both sockets are
// non-blocking and the daemon's loop waits on poll_fd().
#pragma once

#include <linux/can.h>

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "armap/types/time.hpp"

namespace armap::timeserver {

struct ReceivedCanFrame {
  struct can_frame frame {};
  // Kernel receive stamp (SO_TIMESTAMPNS), CLOCK_REALTIME ns: the clock can.log and lidar.pcap
  // share (capture-bundle.md). Read at the receive call when the kernel gave none (counted).
  HostNs host_ns = 0;
};

enum class CanSendStatus : std::uint8_t {
  kSent,
  kWouldBlock,  // the queue is full (EAGAIN/ENOBUFS) or the peer socket is not there yet
  kFailed,      // any other errno (stats().last_errno)
};
const char* to_string(CanSendStatus status);

struct CanTransportStats {
  std::uint64_t frames_received = 0;
  std::uint64_t frames_sent = 0;
  std::uint64_t sends_would_block = 0;
  std::uint64_t sends_failed = 0;
  std::uint64_t rejected_records = 0;    // datagrams that are not exactly one struct can_frame
  std::uint64_t receive_errors = 0;      // recvmmsg failures other than "nothing waiting"
  std::uint64_t kernel_drops = 0;        // SO_RXQ_OVFL: records the kernel dropped (socket full)
  std::uint64_t missing_timestamps = 0;  // records without a kernel stamp
  int last_errno = 0;                    // of the last failed send or receive
};

class CanTransport {
 public:
  virtual ~CanTransport() = default;
  CanTransport() = default;
  CanTransport(const CanTransport&) = delete;
  CanTransport& operator=(const CanTransport&) = delete;

  virtual CanSendStatus send(const struct can_frame& frame) = 0;
  // Fills up to out.size() frames that are waiting, in arrival order; returns how many (0 when
  // none). Never blocks.
  virtual std::size_t receive(std::span<ReceivedCanFrame> out) = 0;
  // Readable when receive() has frames.
  virtual int poll_fd() const = 0;
  virtual const CanTransportStats& stats() const = 0;
  // The interface name for can.log ("can0"): the UNIX transport answers the name it stands in for.
  virtual const std::string& interface_name() const = 0;
};

}  // namespace armap::timeserver
