#include "armap/net/udp_binding.hpp"

namespace armap::net {

const char* to_string(PortRole role) { return role == PortRole::kMsop ? "msop" : "difop"; }

namespace {

io::Ipv4Address parse_or_throw(const config::RigConfig& rig, std::size_t lidar, const char* key,
                               const std::string& text) {
  io::Ipv4Address ip{};
  if (!io::parse_ipv4(text, ip)) {
    throw config::RigConfigError(rig.source_name + ": lidars[" + std::to_string(lidar) + "]." + key +
                                 ": expected a dotted quad, found '" + text + "'");
  }
  return ip;
}

}  // namespace

std::vector<UdpBinding> lidar_bindings(const config::RigConfig& rig, BindAddress address) {
  std::vector<UdpBinding> out;
  for (std::size_t i = 0; i < rig.lidars.size(); ++i) {
    const auto& lidar = rig.lidars[i];
    const io::Ipv4Address host = parse_or_throw(rig, i, "host_ip", lidar.host_ip);
    const io::Ipv4Address sender = parse_or_throw(rig, i, "lidar_ip", lidar.lidar_ip);
    const io::Ipv4Address local = address == BindAddress::kRigHostIp ? host : io::Ipv4Address{};
    for (const PortRole role : {PortRole::kMsop, PortRole::kDifop}) {
      UdpBinding b;
      b.label = lidar.id + "/" + to_string(role);
      b.local_ip = local;
      b.port = role == PortRole::kMsop ? lidar.msop_port : lidar.difop_port;
      b.lidar_index = static_cast<int>(i);
      b.role = role;
      b.expected_src_ip = sender;
      out.push_back(std::move(b));
    }
  }
  return out;
}

}  // namespace armap::net
