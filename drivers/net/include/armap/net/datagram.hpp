// One received UDP datagram and the preallocated batch that holds them.
//
// A DatagramBatch owns all its memory from construction on: a fixed number of slots of a fixed
// payload capacity in one contiguous block, so PacketSource::next() writes into it without
// allocating (the live source hands the slots straight to recvmmsg as iovecs).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "armap/types/time.hpp"
#include "armap/io/udp_frame.hpp"

namespace armap::net {

// Datagram::binding for a datagram that matched no binding (a pcap source without bindings).
inline constexpr std::uint16_t kNoBinding = 0xFFFF;

struct Datagram {
  // Receive time: the kernel's SO_TIMESTAMPNS stamp (CLOCK_REALTIME, the clock lidar.pcap keeps)
  // for a live source, the capture time for a file.
  HostNs host_ns = 0;
  io::UdpEndpoint src;  // the sender (the lidar)
  io::UdpEndpoint dst;  // the address and port it was sent to (this host)
  // Index into the source's bindings (UdpSource::bindings(), PcapSource's bindings): which socket
  // or port it arrived on. kNoBinding when the source has none.
  std::uint16_t binding = kNoBinding;
  // Bytes stored in the slot; less than wire_size only when the datagram did not fit.
  std::uint32_t size = 0;
  // The datagram's full length on the wire (the kernel reports it with MSG_TRUNC).
  std::uint32_t wire_size = 0;
  bool truncated() const { return wire_size > size; }

  std::span<const std::uint8_t> payload() const { return {data_, size}; }

 private:
  friend class DatagramBatch;
  std::uint8_t* data_ = nullptr;  // into the batch's storage
};

class DatagramBatch {
 public:
  static constexpr std::size_t kDefaultSlotBytes = 1500;  // an Ethernet MTU, above the RS-16's 1248 (README)
  static constexpr std::size_t kDefaultCapacity = 64;

  explicit DatagramBatch(std::size_t capacity = kDefaultCapacity, std::size_t slot_bytes = kDefaultSlotBytes);
  DatagramBatch(const DatagramBatch&) = delete;
  DatagramBatch& operator=(const DatagramBatch&) = delete;
  DatagramBatch(DatagramBatch&&) noexcept = default;
  DatagramBatch& operator=(DatagramBatch&&) noexcept = default;

  std::size_t capacity() const { return slots_.size(); }
  std::size_t slot_bytes() const { return slot_bytes_; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == slots_.size(); }
  const Datagram& operator[](std::size_t i) const { return slots_[i]; }
  std::span<const Datagram> datagrams() const { return {slots_.data(), size_}; }
  auto begin() const { return slots_.begin(); }
  auto end() const { return slots_.begin() + static_cast<std::ptrdiff_t>(size_); }

  void clear() { size_ = 0; }

  // For sources: the free slots, to be filled in order and then committed.
  std::size_t free_slots() const { return slots_.size() - size_; }
  Datagram& slot(std::size_t i_from_size) { return slots_[size_ + i_from_size]; }
  std::uint8_t* slot_data(std::size_t i_from_size) { return slots_[size_ + i_from_size].data_; }
  void commit(std::size_t n) { size_ += n; }

 private:
  std::size_t slot_bytes_;
  std::vector<std::uint8_t> storage_;
  std::vector<Datagram> slots_;
  std::size_t size_ = 0;
};

}  // namespace armap::net
