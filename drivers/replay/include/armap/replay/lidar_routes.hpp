// Which socket each recorded lidar datagram leaves from, and where it goes. The bundle's datagrams
// are matched to its own rig's lidars (BundleReader: sender and destination port); each then goes
// out from the TARGET rig's (the daemon's) address for the lidar with the same id, from and to the
// MSOP or DIFOP port (rig.md: source port == destination port). The two rigs differ when the
// replay moves the lidars, e.g. onto the loopback (replay_rig.hpp).
#pragma once

#include <string>
#include <vector>

#include "armap/config/rig_config.hpp"
#include "armap/io/udp_frame.hpp"

namespace armap::replay {

struct LidarSocketRoute {
  std::string label;  // "lidar_h/msop"
  std::string lidar_id;
  int target_lidar = -1;  // index into the target rig's lidars
  bool difop = false;
  io::UdpEndpoint src;  // the target rig's lidar_ip and port: the socket binds it
  io::UdpEndpoint dst;  // the target rig's host_ip and the same port
};

class LidarRoutes {
 public:
  // Throws config::RigConfigError for an address that is not a dotted quad.
  LidarRoutes(const config::RigConfig& bundle_rig, const config::RigConfig& target_rig);

  // Two per target lidar, in its order: MSOP, then DIFOP.
  const std::vector<LidarSocketRoute>& sockets() const { return sockets_; }
  // The socket a record of bundle lidar `bundle_lidar` (BundleReader's lidar_index) leaves from,
  // or -1: it matched no lidar of the bundle's rig, or the target rig has no lidar of that id.
  int route(int bundle_lidar, bool difop) const;
  // Ids of the bundle's lidars that the target rig lacks (their datagrams are not replayed).
  const std::vector<std::string>& lidars_not_in_target() const { return not_in_target_; }

 private:
  std::vector<LidarSocketRoute> sockets_;
  std::vector<int> target_of_bundle_lidar_;
  std::vector<std::string> not_in_target_;
};

}  // namespace armap::replay
