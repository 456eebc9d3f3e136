// Copies of received datagrams (a batch's slots are reused by the next call) and a drain loop.
#pragma once

#include <chrono>
#include <cstdint>
#include <vector>

#include "armap/net/packet_source.hpp"

namespace armap::net::test {

struct Received {
  HostNs host_ns = 0;
  io::UdpEndpoint src, dst;
  std::uint16_t binding = kNoBinding;
  std::uint32_t wire_size = 0;
  std::vector<std::uint8_t> payload;
  bool truncated() const { return wire_size > payload.size(); }
};

inline void append(const DatagramBatch& batch, std::vector<Received>& out) {
  for (const Datagram& d : batch) {
    out.push_back({d.host_ns, d.src, d.dst, d.binding, d.wire_size, {d.payload().begin(), d.payload().end()}});
  }
}

// Reads until `want` datagrams have arrived or nothing has come for `quiet_ms`.
inline std::vector<Received> drain(PacketSource& source, std::size_t want, int quiet_ms = 1000,
                                   std::size_t batch_capacity = 64, std::size_t slot_bytes = 1500) {
  DatagramBatch batch(batch_capacity, slot_bytes);
  std::vector<Received> out;
  while (out.size() < want) {
    if (source.next(batch) > 0) {
      append(batch, out);
      continue;
    }
    if (!source.is_live() && source.end_of_stream()) break;
    if (!source.wait_readable(quiet_ms)) break;
  }
  return out;
}

}  // namespace armap::net::test
