// Fuzz target: core/io PcapReader over a whole file, and parse_udp_frame on every record (the pcap
// PacketSource runs exactly this pair on lidar.pcap).
//
// Invariants checked besides "no crash, no sanitizer report, only IoError":
//   - the tail contract: when the reader ends without an error, 24 + sum(16 + caplen) plus
//     truncated_tail_bytes() is exactly the file size (no byte is lost or invented);
//   - no record is longer than the 262144-byte pcap ceiling; records() counts what next() gave;
//   - a parsed UDP payload lies inside its frame;
//   - what was read writes back through PcapWriter and reads back identical (times and bytes).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "armap/io/io_error.hpp"
#include "armap/io/pcap_format.hpp"
#include "armap/io/pcap_reader.hpp"
#include "armap/io/pcap_writer.hpp"
#include "armap/io/udp_frame.hpp"
#include "fuzz_check.hpp"
#include "fuzz_memory_file.hpp"

namespace {

struct Record {
  armap::HostNs host_ns;
  std::vector<std::uint8_t> data;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace armap::io;
  armap::fuzz::MemoryFile file(data, size);
  std::vector<Record> records;
  std::uint32_t linktype = 0;
  try {
    PcapReader reader(file.path());
    linktype = reader.linktype();
    PcapRecord rec;
    std::uint64_t consumed = kPcapGlobalHeaderSize;
    while (reader.next(rec)) {
      FUZZ_CHECK(rec.data.size() <= kPcapMaxSnaplen);
      consumed += kPcapRecordHeaderSize + rec.data.size();
      UdpView view;
      const char* why = nullptr;
      if (parse_udp_frame(rec.data, reader.linktype(), view, &why)) {
        const std::uint8_t* begin = rec.data.data();
        const std::uint8_t* end = begin + rec.data.size();
        FUZZ_CHECK(view.payload.data() >= begin || view.payload.empty());
        FUZZ_CHECK(view.payload.data() + view.payload.size() <= end || view.payload.empty());
        (void)udp_checksum_ok(view);
        (void)ipv4_header_checksum_ok(view.ip_header);
      } else {
        FUZZ_CHECK(why != nullptr);
      }
      if (records.size() < 64) records.push_back({rec.host_ns, rec.data});
    }
    FUZZ_CHECK(reader.records() >= records.size());
    FUZZ_CHECK(consumed + reader.truncated_tail_bytes() == size);
    FUZZ_CHECK(reader.tail().empty() || reader.tail().offset == consumed);
    FUZZ_CHECK(reader.tail().zero_bytes <= reader.tail().bytes);
  } catch (const IoError&) {
    return 0;  // corruption reported with a reason: the expected outcome for most inputs
  }

  // Round trip of the records kept: the writer's nanosecond little-endian form must read back the
  // same capture times and bytes. An empty record stamped 0 as the last one would be taken for a
  // zero-filled tail (the price pcap_reader.hpp documents), so trailing ones are left out.
  while (!records.empty() && records.back().host_ns == 0 && records.back().data.empty()) records.pop_back();
  armap::fuzz::MemoryFile copy;
  {
    PcapWriter writer(copy.path(), linktype, kPcapMaxSnaplen);
    for (const auto& r : records) {
      if (r.host_ns < 0 || r.host_ns >= (std::int64_t{1} << 32) * armap::kNsPerSecond) return 0;
      writer.write(r.host_ns, r.data);
    }
    writer.close();
  }
  PcapReader again(copy.path());
  PcapRecord rec;
  for (const auto& r : records) {
    FUZZ_CHECK(again.next(rec));
    FUZZ_CHECK(rec.host_ns == r.host_ns);
    FUZZ_CHECK(rec.data == r.data);
  }
  FUZZ_CHECK(!again.next(rec));
  FUZZ_CHECK(again.truncated_tail_bytes() == 0);
  return 0;
}
