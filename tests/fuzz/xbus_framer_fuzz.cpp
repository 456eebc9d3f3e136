// Fuzz target: core/io XbusFramer (the IMU's serial stream, imu.xbus) and XbusFileReader.
//
// The first input byte picks a chunk size (1..256) so that split points vary; the rest is the
// stream. Invariants checked besides "no crash, no sanitizer report, no exception":
//   - every message is exactly the input bytes at its stream_offset, read here independently of the
//     framer (FA BID MID LEN [EXT] DATA CS, sum from BID to CS == 0 mod 256, sensors.md §2.1), and
//     offsets only increase without overlapping;
//   - the accounting is exact: message bytes + garbage + truncated tail == stream bytes;
//   - the result does not depend on how the stream was chunked: pushing it whole gives the same
//     messages and counters, and so does XbusFileReader on the stream as a file, except that the
//     file reader also drops a zero fill ending the file (and a message it cut) as the tail: its
//     tail then starts after the last message, no later than the framer's, and its accounting is
//     as exact.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "armap/io/xbus_file_reader.hpp"
#include "armap/io/xbus_framer.hpp"
#include "armap/io/xbus_message.hpp"
#include "fuzz_check.hpp"
#include "fuzz_memory_file.hpp"

namespace {

struct Outcome {
  std::vector<armap::io::XbusMessage> messages;
  std::uint64_t garbage = 0, bad_checksums = 0, tail = 0;
};

Outcome frame(std::span<const std::uint8_t> stream, std::size_t chunk) {
  armap::io::XbusFramer framer;
  Outcome out;
  armap::io::XbusMessage msg;
  for (std::size_t at = 0; at < stream.size(); at += chunk) {
    framer.push(stream.subspan(at, std::min(chunk, stream.size() - at)));
    while (framer.next(msg)) out.messages.push_back(msg);
  }
  framer.finish();
  while (framer.next(msg)) out.messages.push_back(msg);
  FUZZ_CHECK(framer.messages() == out.messages.size());
  FUZZ_CHECK(framer.stream_bytes() == stream.size());
  out.garbage = framer.garbage_bytes();
  out.bad_checksums = framer.bad_checksums();
  out.tail = framer.truncated_tail_bytes();
  return out;
}

bool same(const Outcome& a, const Outcome& b) {
  if (a.messages.size() != b.messages.size()) return false;
  for (std::size_t i = 0; i < a.messages.size(); ++i) {
    const auto& x = a.messages[i];
    const auto& y = b.messages[i];
    if (x.bus_id != y.bus_id || x.mid != y.mid || x.payload != y.payload || x.stream_offset != y.stream_offset) {
      return false;
    }
  }
  return a.garbage == b.garbage && a.bad_checksums == b.bad_checksums && a.tail == b.tail;
}

// The size of the message's wire form at its offset, after checking it byte by byte. A LEN of 0xFF
// announces a 16-bit big-endian length even when it is below 255 (the framer may accept that).
std::size_t check_wire_form(std::span<const std::uint8_t> stream, const armap::io::XbusMessage& m) {
  const std::size_t at = m.stream_offset;
  FUZZ_CHECK(at + 5 <= stream.size());
  FUZZ_CHECK(stream[at] == 0xFA && stream[at + 1] == m.bus_id && stream[at + 2] == m.mid);
  std::size_t header = 4;
  std::size_t len = stream[at + 3];
  if (len == 0xFF) {
    FUZZ_CHECK(at + 6 <= stream.size());
    len = (std::size_t{stream[at + 4]} << 8) | stream[at + 5];
    header = 6;
  }
  FUZZ_CHECK(len == m.payload.size());
  const std::size_t total = header + len + 1;
  FUZZ_CHECK(at + total <= stream.size());
  FUZZ_CHECK(std::equal(m.payload.begin(), m.payload.end(), stream.begin() + static_cast<std::ptrdiff_t>(at + header)));
  unsigned sum = 0;
  for (std::size_t i = at + 1; i < at + total; ++i) sum += stream[i];
  FUZZ_CHECK(sum % 256 == 0);
  return total;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::size_t chunk = std::size_t{data[0]} + 1;
  const std::span<const std::uint8_t> stream(data + 1, size - 1);

  const Outcome chunked = frame(stream, chunk);
  std::uint64_t message_bytes = 0;
  std::uint64_t next_free = 0;
  for (const auto& m : chunked.messages) {
    FUZZ_CHECK(m.stream_offset >= next_free);
    const std::size_t wire_size = check_wire_form(stream, m);
    next_free = m.stream_offset + wire_size;
    message_bytes += wire_size;
  }
  FUZZ_CHECK(message_bytes + chunked.garbage + chunked.tail == stream.size());

  FUZZ_CHECK(same(chunked, frame(stream, std::max<std::size_t>(stream.size(), 1))));

  armap::fuzz::MemoryFile file(stream.data(), stream.size());
  armap::io::XbusFileReader reader(file.path());
  Outcome from_file;
  armap::io::XbusMessage msg;
  while (reader.next(msg)) from_file.messages.push_back(msg);
  from_file.garbage = reader.garbage_bytes();
  from_file.bad_checksums = reader.bad_checksums();
  from_file.tail = reader.truncated_tail_bytes();
  const armap::io::DroppedTail& tail = reader.tail();
  FUZZ_CHECK(tail.bytes == from_file.tail);
  FUZZ_CHECK(tail.empty() || tail.offset + tail.bytes == stream.size());
  FUZZ_CHECK(tail.empty() || tail.offset >= next_free);
  FUZZ_CHECK(tail.zero_bytes <= tail.bytes);
  FUZZ_CHECK(from_file.tail >= chunked.tail);
  FUZZ_CHECK(message_bytes + from_file.garbage + from_file.tail == stream.size());
  if (stream.empty() || stream.back() != 0) {
    FUZZ_CHECK(same(chunked, from_file));
  } else {
    Outcome same_counts = from_file;
    same_counts.garbage = chunked.garbage;
    same_counts.tail = chunked.tail;
    FUZZ_CHECK(same(chunked, same_counts));
  }
  return 0;
}
