#include "armap/bundle/lidar_addresses.hpp"

namespace armap::bundle {

LidarAddresses::LidarAddresses(const config::RigConfig& rig) {
  entries_.reserve(rig.lidars.size());
  for (const auto& l : rig.lidars) {
    Entry e;
    e.valid = io::parse_ipv4(l.lidar_ip, e.lidar_ip) && io::parse_ipv4(l.host_ip, e.host_ip);
    e.msop_port = l.msop_port;
    e.difop_port = l.difop_port;
    entries_.push_back(e);
  }
}

LidarMatch LidarAddresses::match(const io::UdpView& udp) const {
  LidarMatch m;
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    const Entry& e = entries_[i];
    if (!e.valid || udp.src.ip != e.lidar_ip) continue;
    if (udp.dst.port == e.msop_port || udp.dst.port == e.difop_port) {
      m.lidar_index = static_cast<int>(i);
      m.is_difop = udp.dst.port == e.difop_port;
    }
  }
  return m;
}

}  // namespace armap::bundle
