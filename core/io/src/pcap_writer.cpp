#include "armap/io/pcap_writer.hpp"

#include <algorithm>
#include <array>

#include "armap/io/byte_order.hpp"
#include "armap/io/io_error.hpp"

namespace armap::io {

PcapWriter::PcapWriter(const std::string& path, std::uint32_t linktype, std::uint32_t snaplen) : snaplen_(snaplen) {
  if (snaplen == 0 || snaplen > kPcapMaxSnaplen) {
    throw IoError(path, "snaplen " + std::to_string(snaplen) + " outside 1..262144");
  }
  file_ = FileHandle(path, FileHandle::Mode::kCreate);
  std::array<std::uint8_t, kPcapGlobalHeaderSize> g{};
  store_le32(g.data(), kPcapMagicNano);
  store_le16(g.data() + 4, 2);
  store_le16(g.data() + 6, 4);
  // thiszone and sigfigs stay 0: timestamps are UTC and their accuracy is not claimed.
  store_le32(g.data() + 16, snaplen);
  store_le32(g.data() + 20, linktype);
  file_.write(g.data(), g.size());
  bytes_ = g.size();
}

void PcapWriter::write(HostNs host_ns, std::span<const std::uint8_t> frame) {
  constexpr HostNs kMaxNs = (HostNs{1} << 32) * kNsPerSecond;
  if (host_ns < 0 || host_ns >= kMaxNs) {
    throw IoError(path(), "record " + std::to_string(records_ + 1) + ": timestamp " + std::to_string(host_ns) +
                              " ns outside the pcap range [0, 2^32 s)");
  }
  const auto caplen = static_cast<std::uint32_t>(std::min<std::size_t>(frame.size(), snaplen_));
  const auto orig_len = static_cast<std::uint32_t>(std::min<std::size_t>(frame.size(), UINT32_MAX));
  std::array<std::uint8_t, kPcapRecordHeaderSize> h{};
  store_le32(h.data(), static_cast<std::uint32_t>(host_ns / kNsPerSecond));
  store_le32(h.data() + 4, static_cast<std::uint32_t>(host_ns % kNsPerSecond));
  store_le32(h.data() + 8, caplen);
  store_le32(h.data() + 12, orig_len);
  file_.write(h.data(), h.size());
  file_.write(frame.data(), caplen);
  ++records_;
  bytes_ += h.size() + caplen;
}

}  // namespace armap::io
