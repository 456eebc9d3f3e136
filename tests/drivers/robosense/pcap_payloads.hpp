// UDP payloads of a pcap file in file order, through armap_io (the same reader the tool uses).
#pragma once

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "armap/io/pcap_reader.hpp"
#include "armap/io/udp_frame.hpp"

namespace armap::robosense::test {

struct Datagram {
  HostNs host_ns = 0;
  std::uint16_t src_port = 0, dst_port = 0;
  std::vector<std::uint8_t> payload;
};

inline std::vector<Datagram> read_udp_payloads(const std::string& path) {
  io::PcapReader reader(path);
  io::PcapRecord rec;
  std::vector<Datagram> out;
  while (reader.next(rec)) {
    io::UdpView v;
    const char* why = nullptr;
    if (!io::parse_udp_frame(rec.data, reader.linktype(), v, &why)) continue;
    out.push_back({rec.host_ns, v.src.port, v.dst.port, {v.payload.begin(), v.payload.end()}});
  }
  return out;
}

// $ARMAP_SHARED_DATA/<rel>, or "" when the variable or the file is missing (tests then skip).
inline std::string shared_data(const std::string& rel) {
  const char* root = std::getenv("ARMAP_SHARED_DATA");
  if (!root || !*root) return "";
  const std::filesystem::path p = std::filesystem::path(root) / rel;
  return std::filesystem::exists(p) ? p.string() : "";
}

inline std::string source_dir() {
  const char* s = std::getenv("ARMAP_SOURCE_DIR");
  return s ? s : "";
}

}  // namespace armap::robosense::test
