// Reader for classic pcap files (micro- or nanosecond, either byte order).
//
// Written on plain file I/O rather than libpcap because a bundle cut off by a power loss must be
// read up to its last complete record with the dropped tail counted exactly, and because hostile
// input must end in an IoError, never a crash. Corruption in the middle (impossible lengths,
// out-of-range timestamps) is an IoError naming the record number (1-based, as Wireshark counts)
// and its byte offset; an incomplete last record is not an error: next() returns false and
// truncated_tail_bytes() says how many bytes it held. A run of zero bytes to the end of the file
// (what a power loss can leave on a journalling file system) is counted as tail too; the price is
// that a genuine empty record stamped 1970-01-01 00:00:00 as the very last record would be as well.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "armap/core/time.hpp"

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
  std::uint64_t truncated_tail_bytes() const { return truncated_tail_bytes_; }
  const std::string& path() const { return path_; }

 private:
  std::uint32_t field(const std::uint8_t* p) const;
  // True when everything from `offset` to the end of the file is zero (see next()).
  bool rest_is_zero(std::uint64_t offset);

  std::string path_;
  std::unique_ptr<detail::BufferedReader> in_;
  std::uint32_t linktype_ = 0;
  std::uint32_t snaplen_ = 0;
  std::uint32_t max_caplen_ = 0;
  bool nanosecond_ = false;
  bool swapped_ = false;
  bool done_ = false;
  std::uint64_t records_ = 0;
  std::uint64_t truncated_tail_bytes_ = 0;
};

}  // namespace armap::io
