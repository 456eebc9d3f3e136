// MTData2 (0x36) payload parser: `DataID u16 BE | Size u8 | Data[Size]` packets back to back
// (sensors.md §2.4, ETH parse_MTData2). Pure: no I/O, no allocation, no exceptions.
//
// Policy for bad input, so a damaged message loses as little as possible:
//  - a packet header or body that runs past the payload end stops parsing (kTruncated*);
//  - a known data type whose size does not fit its format, or an integer type with frame/format
//    bits set, is skipped (its size byte still frames the rest) and reported;
//  - an unknown data id is skipped and counted, never an error.
// The first problem is the status; everything decoded before and after it stays in `values`.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "armap/xsens/mtdata2_values.hpp"

namespace armap::xsens {

enum class Mtdata2Status : std::uint8_t {
  kOk,
  kTruncatedHeader,  // fewer than 3 bytes left for a packet header
  kTruncatedData,    // the size byte claims more bytes than remain
  kSizeMismatch,     // size does not match the data type in this number format
  kBadFormatBits,    // an integer-valued type (counter, time, status) with frame/format bits set
};

struct Mtdata2Result {
  Mtdata2Status status = Mtdata2Status::kOk;
  std::uint16_t data_id = 0;        // the packet the first problem is in
  std::uint16_t offset = 0;         // its byte offset in the payload
  std::uint16_t size = 0;           // its size byte (kTruncatedData, kSizeMismatch)
  std::uint16_t expected_size = 0;  // what the data type needs (kSizeMismatch); 0 = "8 + 4n"
  std::uint16_t packets = 0;        // packets decoded
  std::uint16_t unknown_packets = 0;
  std::uint16_t bad_packets = 0;  // skipped for kSizeMismatch / kBadFormatBits
  bool ok() const { return status == Mtdata2Status::kOk; }
};

// Decodes `payload` into `values` (reset first). Never throws.
Mtdata2Result parse_mtdata2(std::span<const std::uint8_t> payload, Mtdata2Values& values);

std::string_view mtdata2_status_name(Mtdata2Status s);
// "size mismatch: data id 0x4020 (Acceleration, float32) at payload offset 7 has 10 bytes, needs 12".
// Allocates: for logs and tests, not the hot path.
std::string describe(const Mtdata2Result& r);

// Running counts over a stream of messages (what the session reports as health).
struct Mtdata2Counters {
  std::uint64_t messages = 0;
  std::uint64_t clean_messages = 0;
  std::uint64_t unknown_packets = 0;
  std::uint64_t bad_packets = 0;
  std::uint64_t truncated_messages = 0;
  void add(const Mtdata2Result& r);
};

}  // namespace armap::xsens
