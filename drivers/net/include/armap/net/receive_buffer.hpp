// Sizing a UDP socket's kernel receive buffer for the lidars' bursts.
//
// Two RS-16 at 10 Hz send ~1500 MSOP datagrams/s of 1248 bytes (sensors.md §1); a pipeline stall
// of a few hundred milliseconds must not overflow the socket, so the rig asks for
// daemon.udp_receive_buffer_bytes (8 MiB). Linux doubles the requested SO_RCVBUF (the extra half
// is bookkeeping, socket(7)) and silently caps the request at net.core.rmem_max (212992 on a stock
// kernel); SO_RCVBUFFORCE bypasses the cap but needs CAP_NET_ADMIN. So the effective value is
// always read back and a shortfall reported, naming the sysctl to raise.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace armap::net {

struct ReceiveBufferReport {
  std::int64_t requested_bytes = 0;
  // What getsockopt(SO_RCVBUF) reports: twice the granted request, per socket(7).
  std::int64_t kernel_bytes = 0;
  bool forced = false;  // SO_RCVBUFFORCE was permitted (CAP_NET_ADMIN)
  // The usable half is below the request: the kernel capped it at net.core.rmem_max.
  bool short_of_request() const { return kernel_bytes / 2 < requested_bytes; }
};

// Sets the receive buffer of `fd` to `requested_bytes`: SO_RCVBUFFORCE first when `try_force`,
// then SO_RCVBUF; reads the effective value back. Throws NetError only if the socket refuses both
// calls outright.
ReceiveBufferReport set_receive_buffer(int fd, std::int64_t requested_bytes, bool try_force);

// The warning for a short buffer ("" if it is not short): the request, what was granted, and how
// to raise the limit (sysctl -w net.core.rmem_max=N, or CAP_NET_ADMIN for SO_RCVBUFFORCE).
std::string receive_buffer_warning(const std::string& socket_label, const ReceiveBufferReport& report);

// net.core.rmem_max from /proc/sys/net/core/rmem_max, if readable.
std::optional<std::int64_t> read_rmem_max();

}  // namespace armap::net
