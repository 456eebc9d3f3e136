// Streaming Xbus framer: bytes in (in any chunking), checked messages out.
// imu.xbus holds exactly what the serial port delivered, line garbage included, so the framer
// resynchronises instead of failing: garbage and bad checksums are counted, never thrown.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "armap/io/xbus_message.hpp"

namespace armap::io {

class XbusFramer {
 public:
  // Claimed lengths above max_payload are taken as garbage at once instead of waiting for that
  // many bytes: a live reader (115200 bit/s ~ 11.5 kB/s) would otherwise stall behind a false
  // preamble with a large extended length.
  explicit XbusFramer(std::size_t max_payload = kXbusMaxPayload);

  void push(std::span<const std::uint8_t> bytes);
  // The next complete message with a valid checksum, or false when more bytes are needed. On a
  // bad checksum the framer steps one byte past that preamble and searches again, so a corrupt
  // message never hides the next good one. No allocation after warm-up (out.payload's capacity
  // and the internal buffer are reused).
  bool next(XbusMessage& out);
  // No more bytes will come: an incomplete message left at the end becomes the truncated tail,
  // unless a valid message after it shows it was a false preamble (then it is garbage).
  void finish();

  std::uint64_t messages() const { return messages_; }
  // Bytes not inside any valid message (excluding the truncated tail).
  std::uint64_t garbage_bytes() const { return garbage_bytes_; }
  // Complete candidate frames whose checksum failed (false preambles in garbage count too).
  std::uint64_t bad_checksums() const { return bad_checksums_; }
  // After finish() and next() returned false: the bytes of the incomplete last message.
  std::uint64_t truncated_tail_bytes() const;
  // Bytes pushed so far.
  std::uint64_t stream_bytes() const { return base_ + buf_.size(); }
  // Stream offset just past the last valid message (0 before the first).
  std::uint64_t last_message_end() const { return last_message_end_; }

 private:
  void discard(std::size_t n);

  std::size_t max_payload_;
  std::vector<std::uint8_t> buf_;
  // sums_[i] = (buf_[0] + ... + buf_[i-1]) mod 256, so any candidate's checksum is one
  // subtraction: dense false preambles with long claimed lengths cost O(1) each, not O(length).
  std::vector<std::uint8_t> sums_{0};
  std::size_t head_ = 0;    // first unexamined byte in buf_
  std::uint64_t base_ = 0;  // stream offset of buf_[0]
  bool finished_ = false;
  std::optional<std::uint64_t> tail_start_;  // stream offset where an incomplete message began
  std::uint64_t messages_ = 0;
  std::uint64_t last_message_end_ = 0;
  std::uint64_t garbage_bytes_ = 0;
  std::uint64_t bad_checksums_ = 0;
};

}  // namespace armap::io
