// Test-local byte readers: the tests decode wire bytes themselves, never with the encoders' code.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

namespace armap::sim::test {

inline std::uint16_t be16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] << 8 | p[1]); }
inline std::uint32_t be24(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) << 16 | static_cast<std::uint32_t>(p[1]) << 8 | p[2];
}
inline std::uint32_t be32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) << 24 | static_cast<std::uint32_t>(p[1]) << 16 |
         static_cast<std::uint32_t>(p[2]) << 8 | p[3];
}
inline std::uint32_t le32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[3]) << 24 | static_cast<std::uint32_t>(p[2]) << 16 |
         static_cast<std::uint32_t>(p[1]) << 8 | p[0];
}
inline std::uint64_t le64(const std::uint8_t* p) { return static_cast<std::uint64_t>(le32(p + 4)) << 32 | le32(p); }
inline float bef32(const std::uint8_t* p) {
  const std::uint32_t bits = be32(p);
  float f = 0;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

inline std::optional<std::vector<std::uint8_t>> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
}

// $ARMAP_SHARED_DATA/<relative>, or "" when the variable is unset.
inline std::string shared_data_path(const std::string& relative) {
  const char* dir = std::getenv("ARMAP_SHARED_DATA");
  return dir ? std::string(dir) + "/" + relative : std::string();
}

// Minimal libpcap reader (classic format, either timestamp resolution, little-endian files):
// returns each record's UDP payload for Ethernet/IPv4/UDP frames.
struct PcapUdp {
  std::uint16_t dst_port = 0;
  std::vector<std::uint8_t> payload;
};
inline std::vector<PcapUdp> read_pcap_udp(const std::vector<std::uint8_t>& file) {
  std::vector<PcapUdp> out;
  if (file.size() < 24) return out;
  std::size_t off = 24;
  while (off + 16 <= file.size()) {
    const std::uint32_t incl = le32(&file[off + 8]);
    off += 16;
    if (off + incl > file.size()) break;
    const std::uint8_t* f = &file[off];
    if (incl >= 42 && f[12] == 0x08 && f[13] == 0x00 && f[23] == 17) {
      const std::size_t ihl = (f[14] & 0x0F) * 4u;
      const std::uint8_t* udp = f + 14 + ihl;
      PcapUdp u;
      u.dst_port = be16(udp + 2);
      u.payload.assign(udp + 8, f + incl);
      out.push_back(std::move(u));
    }
    off += incl;
  }
  return out;
}

}  // namespace armap::sim::test
