// Appending writer of classic nanosecond pcap files (magic 0xa1b23c4d, little-endian), the form
// lidar.pcap takes in a capture bundle (capture-bundle.md): Wireshark, tcpdump and every pcap
// library read it.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "armap/types/time.hpp"
#include "armap/io/file_handle.hpp"
#include "armap/io/pcap_format.hpp"

namespace armap::io {

class PcapWriter {
 public:
  // Creates (or truncates) the file and writes the global header.
  explicit PcapWriter(const std::string& path, std::uint32_t linktype = kLinktypeEthernet,
                      std::uint32_t snaplen = 65535);

  // Appends one record. A frame longer than snaplen is cut to snaplen with orig_len kept, as
  // libpcap does. host_ns must lie in [0, 2^32 s) (the format's unsigned 32-bit seconds).
  void write(HostNs host_ns, std::span<const std::uint8_t> frame);
  void flush() { file_.flush(); }
  // fflush + fsync: every record written so far survives a power loss.
  void sync() { file_.sync(); }
  // Closes and reports deferred write errors; the destructor closes silently.
  void close() { file_.close(); }

  std::uint64_t records() const { return records_; }
  // Bytes in the file including the 24-byte global header.
  std::uint64_t bytes() const { return bytes_; }
  std::uint32_t snaplen() const { return snaplen_; }
  const std::string& path() const { return file_.path(); }

 private:
  FileHandle file_;
  std::uint32_t snaplen_;
  std::uint64_t records_ = 0;
  std::uint64_t bytes_ = 0;
};

}  // namespace armap::io
