// Which (address, port) pairs the lidar sources listen on, derived from the rig file: per lidar an
// MSOP and a DIFOP port on the rig's host_ip (rig.md: lidar_h 6699/7788, lidar_t 6700/7789).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "armap/config/rig_config.hpp"
#include "armap/io/udp_frame.hpp"

namespace armap::net {

enum class PortRole : std::uint8_t { kMsop, kDifop };
const char* to_string(PortRole role);

struct UdpBinding {
  std::string label;         // "lidar_h/msop": names the socket in warnings and statistics
  io::Ipv4Address local_ip;  // 0.0.0.0 = INADDR_ANY
  std::uint16_t port = 0;    // 0: the kernel picks one (tests); UdpSource::local_endpoint() tells it
  int lidar_index = -1;      // index into RigConfig::lidars, -1 if none
  PortRole role = PortRole::kMsop;
  // The sender the rig expects (lidar_ip). Sources report the real sender in Datagram::src; a file
  // source can filter on it (PcapSourceOptions::match_source_ip).
  std::optional<io::Ipv4Address> expected_src_ip;
};

enum class BindAddress : std::uint8_t {
  kRigHostIp,  // the rig's host_ip: the backpack, where that address is on the lidar interface
  kAny,        // INADDR_ANY: desks and tests, where host_ip is not configured on any interface
};

// Four bindings for the rig's two lidars: lidar order, MSOP before DIFOP. Throws
// config::RigConfigError if a lidar's host_ip or lidar_ip is not a dotted quad.
std::vector<UdpBinding> lidar_bindings(const config::RigConfig& rig, BindAddress address = BindAddress::kRigHostIp);

}  // namespace armap::net
