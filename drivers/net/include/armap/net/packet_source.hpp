// The one interface the lidar decoders read from, live or recorded (DESIGN.md "Interfaces worth
// having early", modelled on ouster-sdk's PacketSource, research/architecture.md §1.1), so the
// same decoder code runs on the rig's sockets and on a bundle's lidar.pcap.
//
// Semantics:
//   - next(batch) clears the batch, fills it with up to batch.capacity() datagrams and returns how
//     many. It never blocks and never allocates. Datagrams of one binding come in arrival order;
//     a live source interleaves bindings in whole runs per socket (route by Datagram::binding),
//     a file source keeps file order.
//   - Live (is_live() true): 0 means nothing is waiting right now, never the end; wait for data
//     with wait_readable(timeout) or by polling fds() in the caller's own loop. end_of_stream()
//     stays false.
//   - File (is_live() false): datagrams come as fast as next() is called (pacing is the replayer's
//     job). 0 means the end; end_of_stream() is then true, and error() says why if the file ended
//     in corruption rather than cleanly (everything before the bad record was delivered).
#pragma once

#include <cstddef>
#include <span>
#include <string>

#include "armap/net/datagram.hpp"

namespace armap::net {

class PacketSource {
 public:
  virtual ~PacketSource() = default;
  PacketSource() = default;
  PacketSource(const PacketSource&) = delete;
  PacketSource& operator=(const PacketSource&) = delete;

  virtual std::size_t next(DatagramBatch& batch) = 0;
  virtual bool is_live() const = 0;
  virtual bool end_of_stream() const = 0;
  // Blocks up to timeout_ms (negative: forever) until next() has something to return. A file
  // source returns true at once (false once at its end). False on timeout.
  virtual bool wait_readable(int timeout_ms) = 0;
  // Descriptors to poll for POLLIN in a caller's own poll loop (empty for a file source).
  virtual std::span<const int> fds() const = 0;
  // Empty unless the stream ended in an error.
  virtual const std::string& error() const = 0;
};

}  // namespace armap::net
