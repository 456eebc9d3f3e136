// Recorded lidar datagrams from a pcap file (a bundle's lidar.pcap, or any capture tcpdump or
// Wireshark wrote), read with core/io's PcapReader and parse_udp_frame: the same Datagram a live
// UdpSource gives, stamped with the capture time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <exception>
#include <span>
#include <string>
#include <vector>

#include "armap/net/packet_source.hpp"
#include "armap/net/udp_binding.hpp"
#include "armap/io/pcap_format.hpp"
#include "armap/io/pcap_reader.hpp"

namespace armap::net {

// With bindings, a datagram is delivered only if its destination port is a binding's port (port 0
// never matches), with Datagram::binding = that binding's index; without, every UDP datagram is
// delivered with kNoBinding. A corrupt record ends the stream (error()); with rethrow_errors the
// next() after the last good datagram throws the reader's io::IoError instead of returning 0.
struct PcapSourceOptions {
  std::vector<UdpBinding> bindings;   // which datagrams are wanted, and their Datagram::binding
  bool match_destination_ip = false;  // also require dst == the binding's local_ip (unless 0.0.0.0)
  bool match_source_ip = false;       // also require src == the binding's expected_src_ip (if any)
  bool rethrow_errors = false;        // offline readers: corruption throws, as PcapReader does
};

struct PcapSourceStats {
  std::uint64_t records = 0;                  // pcap records read
  std::uint64_t datagrams = 0;                // delivered
  std::uint64_t not_udp = 0;                  // frames that are not one whole IPv4/UDP datagram
  std::uint64_t unmatched = 0;                // UDP datagrams no binding wanted
  std::uint64_t truncated = 0;                // delivered, but larger than the batch slot
  std::uint64_t cut_frames = 0;               // records whose caplen < orig_len (snaplen cut)
  const char* last_not_udp_reason = nullptr;  // parse_udp_frame's reason for the latest not_udp
};

class PcapSource final : public PacketSource {
 public:
  // Opens the file (io::IoError if it is missing or not a classic pcap).
  explicit PcapSource(const std::string& path, PcapSourceOptions options = {});

  std::size_t next(DatagramBatch& batch) override;
  bool is_live() const override { return false; }
  bool end_of_stream() const override { return end_; }
  bool wait_readable(int) override { return !end_; }
  std::span<const int> fds() const override { return {}; }
  const std::string& error() const override { return error_; }

  const std::vector<UdpBinding>& bindings() const { return options_.bindings; }
  const PcapSourceStats& stats() const { return stats_; }
  // The reader's tail report: bytes of an incomplete last record (a bundle cut off mid-write).
  std::uint64_t truncated_tail_bytes() const { return reader_.truncated_tail_bytes(); }
  // What the pcap reader dropped after its last complete record (io::describe words it).
  const io::DroppedTail& tail() const { return reader_.tail(); }
  std::uint32_t linktype() const { return reader_.linktype(); }
  // Bytes of the file read so far (headers included), for progress.
  std::uint64_t file_bytes_read() const { return file_bytes_read_; }

 private:
  // Index of the binding that wants this datagram, kNoBinding if none does, or -1 to drop it.
  int match(const io::UdpView& view) const;

  PcapSourceOptions options_;
  io::PcapReader reader_;
  io::PcapRecord record_;
  PcapSourceStats stats_;
  std::uint64_t file_bytes_read_ = io::kPcapGlobalHeaderSize;
  bool end_ = false;
  std::string error_;
  std::exception_ptr failure_;
};

}  // namespace armap::net
