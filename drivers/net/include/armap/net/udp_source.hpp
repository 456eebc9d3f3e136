// Live lidar datagrams from one non-blocking UDP socket per binding (rig.md: MSOP and DIFOP port
// per lidar), received with recvmmsg in batches.
//
// Per datagram the kernel supplies, through control messages: the receive time (SO_TIMESTAMPNS,
// CLOCK_REALTIME, taken when the packet reached the socket, not when we read it, so a late read
// does not skew lidar timing), the destination address (IP_PKTINFO) and the socket's cumulative
// drop count (SO_RXQ_OVFL). A datagram larger than the batch slot is reported truncated with its
// real length (MSG_TRUNC), never silently cut.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "armap/net/packet_source.hpp"
#include "armap/net/receive_buffer.hpp"
#include "armap/net/udp_binding.hpp"

namespace armap::net {

struct UdpSourceOptions {
  std::int64_t receive_buffer_bytes = 8 << 20;  // the rig's daemon.udp_receive_buffer_bytes; 0: kernel default
  bool try_force_receive_buffer = true;         // SO_RCVBUFFORCE (CAP_NET_ADMIN) before SO_RCVBUF
  std::size_t recvmmsg_batch = 64;              // most datagrams one recvmmsg call returns per socket
  std::function<void(std::string_view)> warn;   // every warning (short receive buffer); default: stderr
};

struct SocketStats {
  std::uint64_t datagrams = 0;
  std::uint64_t bytes = 0;  // as received (truncated datagrams count their stored bytes)
  std::uint64_t truncated = 0;
  // The kernel's count of datagrams dropped on this socket for lack of buffer space, as of the
  // latest datagram received (SO_RXQ_OVFL stamps each datagram with the count at its arrival).
  std::uint64_t kernel_drops = 0;
  std::uint64_t missing_timestamps = 0;  // stamped with clock_gettime instead (should stay 0)
  std::uint64_t receive_errors = 0;      // recvmmsg failures other than "nothing waiting"
  int last_errno = 0;
};

class UdpSource final : public PacketSource {
 public:
  // Opens, configures and binds one socket per binding (SO_REUSEADDR, non-blocking,
  // timestamps, receive buffer). Throws NetError naming the binding and the errno on failure.
  explicit UdpSource(std::vector<UdpBinding> bindings, UdpSourceOptions options = {});
  ~UdpSource() override;

  std::size_t next(DatagramBatch& batch) override;
  bool is_live() const override { return true; }
  bool end_of_stream() const override { return false; }
  bool wait_readable(int timeout_ms) override;
  std::span<const int> fds() const override { return fds_; }
  const std::string& error() const override { return error_; }

  const std::vector<UdpBinding>& bindings() const { return bindings_; }
  // The bound address of binding i (the kernel's port when the binding asked for 0).
  const io::UdpEndpoint& local_endpoint(std::size_t i) const { return local_[i]; }
  const ReceiveBufferReport& receive_buffer(std::size_t i) const { return rcvbuf_[i]; }
  const SocketStats& stats(std::size_t i) const { return stats_[i]; }
  // Warnings issued while setting up (also handed to options.warn).
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  struct Scratch;
  std::size_t receive_from(std::size_t socket, DatagramBatch& batch);

  std::vector<UdpBinding> bindings_;
  UdpSourceOptions options_;
  std::vector<int> fds_;
  std::vector<io::UdpEndpoint> local_;
  std::vector<ReceiveBufferReport> rcvbuf_;
  std::vector<SocketStats> stats_;
  std::vector<std::string> warnings_;
  std::unique_ptr<Scratch> scratch_;  // recvmmsg headers, iovecs, addresses, control buffers
  std::size_t first_socket_ = 0;      // rotates so that no socket is always read last
  std::string error_;
};

}  // namespace armap::net
