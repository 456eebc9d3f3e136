#include "armap/replay/lidar_routes.hpp"

namespace armap::replay {

namespace {

io::Ipv4Address address(const std::string& text, const std::string& key) {
  io::Ipv4Address a{};
  if (!io::parse_ipv4(text, a)) throw config::RigConfigError(key + ": expected a dotted quad, got '" + text + "'");
  return a;
}

}  // namespace

LidarRoutes::LidarRoutes(const config::RigConfig& bundle_rig, const config::RigConfig& target_rig) {
  for (std::size_t i = 0; i < target_rig.lidars.size(); ++i) {
    const config::LidarConfig& l = target_rig.lidars[i];
    const std::string key = "lidars[" + std::to_string(i) + "]";
    const io::Ipv4Address from = address(l.lidar_ip, key + ".lidar_ip");
    const io::Ipv4Address to = address(l.host_ip, key + ".host_ip");
    for (const bool difop : {false, true}) {
      const std::uint16_t port = difop ? l.difop_port : l.msop_port;
      sockets_.push_back({l.id + (difop ? "/difop" : "/msop"), l.id, static_cast<int>(i), difop, {from, port},
                          {to, port}});
    }
  }
  for (const config::LidarConfig& l : bundle_rig.lidars) {
    const int t = target_rig.lidar_index(l.id);
    target_of_bundle_lidar_.push_back(t);
    if (t < 0) not_in_target_.push_back(l.id);
  }
}

int LidarRoutes::route(int bundle_lidar, bool difop) const {
  if (bundle_lidar < 0 || static_cast<std::size_t>(bundle_lidar) >= target_of_bundle_lidar_.size()) return -1;
  const int t = target_of_bundle_lidar_[static_cast<std::size_t>(bundle_lidar)];
  return t < 0 ? -1 : 2 * t + (difop ? 1 : 0);
}

}  // namespace armap::replay
