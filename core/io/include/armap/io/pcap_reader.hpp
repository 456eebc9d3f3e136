// Reader for classic pcap files (micro- or nanosecond, either byte order).
//
// Written on plain file I/O rather than libpcap because a bundle cut off by a power loss must be
// read up to its last complete record with the dropped tail counted exactly, and because hostile
// input must end in an IoError, never a crash.
//
// The tail (dropped_tail.hpp): next() returns false and tail() says what was dropped when
//   - the last record is incomplete (header or body cut short);
//   - a run of zero bytes reaches the end of the file (what a power loss leaves on a journalling
//     file system), including a record whose bytes run into that zero fill and that does not end
//     at the end of the file: it was cut and padded. The price: a genuine empty record stamped
//     1970-01-01 00:00:00, or a record ending in zero bytes, right before such a fill counts as
//     tail too;
//   - a record header is impossible (caplen beyond snaplen or 262144, timestamp fraction out of
//     range) and no plausible chain of records starts anywhere after it: garbage to the end.
// An impossible header with valid records after it is corruption in the middle: an IoError naming
// the record number (1-based, as Wireshark counts), its byte offset and where records resume.
// pcap has no record checksum, so a record cut short and then completed by garbage bytes reads as
// a whole one; the decoders above reject its payload.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "armap/types/time.hpp"
#include "armap/io/dropped_tail.hpp"

namespace armap::io {

namespace detail {
class BufferedReader;
}

struct PcapRecord {
  HostNs host_ns = 0;          // capture time (realtime clock in bundles)
  std::uint32_t orig_len = 0;  // length on the wire; data.size() is the captured length
  std::vector<std::uint8_t> data;
};

class PcapReader {
 public:
  // Opens the file and validates its global header (IoError if missing, short or not pcap).
  explicit PcapReader(const std::string& path);
  ~PcapReader();
  PcapReader(PcapReader&&) noexcept;
  PcapReader& operator=(PcapReader&&) noexcept;

  // The next record into `out`, reusing out.data's capacity; false at the end (or at a truncated
  // tail). After an IoError the reader stays at its end.
  bool next(PcapRecord& out);

  std::uint32_t linktype() const { return linktype_; }
  bool nanosecond() const { return nanosecond_; }
  bool byte_swapped() const { return swapped_; }
  std::uint32_t snaplen() const { return snaplen_; }
  std::uint64_t records() const { return records_; }
  std::uint64_t truncated_tail_bytes() const { return tail_.bytes; }
  // What was dropped after the last complete record (empty until next() returned false).
  const DroppedTail& tail() const { return tail_; }
  const std::string& path() const { return path_; }

 private:
  std::uint32_t field(const std::uint8_t* p) const;
  // True when everything from `offset` to the end of the file is zero (see next()).
  bool rest_is_zero(std::uint64_t offset);
  // Ends the reading: everything from `offset` is the dropped tail.
  bool end_with_tail(std::uint64_t offset, bool garbage);
  // A header whose fields a real record could have (lengths, fraction, time near the last one).
  bool plausible_header(const std::uint8_t* h) const;
  // The first offset after `offset` where two plausible records follow each other (or one ends
  // exactly at the end of the file), if any.
  std::optional<std::uint64_t> find_resync(std::uint64_t offset);

  std::string path_;
  std::unique_ptr<detail::BufferedReader> in_;
  std::uint32_t linktype_ = 0;
  std::uint32_t snaplen_ = 0;
  std::uint32_t max_caplen_ = 0;
  bool nanosecond_ = false;
  bool swapped_ = false;
  bool done_ = false;
  std::uint64_t records_ = 0;
  std::uint64_t size_ = 0;        // file size at open
  std::uint64_t zero_start_ = 0;  // where the run of zero bytes ending the file begins (size_ if none)
  std::uint32_t last_sec_ = 0;    // seconds of the last record read
  DroppedTail tail_;
};

}  // namespace armap::io
