// Which of the rig's lidars a datagram came from: its source address and destination port,
// parsed from the rig once (not per datagram).
#pragma once

#include <vector>

#include "armap/config/rig_config.hpp"
#include "armap/io/udp_frame.hpp"

namespace armap::bundle {

struct LidarMatch {
  int lidar_index = -1;  // index into rig.lidars, -1 when no lidar matches
  bool is_difop = false;
};

class LidarAddresses {
 public:
  explicit LidarAddresses(const config::RigConfig& rig);
  LidarMatch match(const io::UdpView& udp) const;
  // The destination the rig expects for lidar i (its host_ip).
  const io::Ipv4Address& host_ip(std::size_t i) const { return entries_[i].host_ip; }

 private:
  struct Entry {
    io::Ipv4Address lidar_ip{};
    io::Ipv4Address host_ip{};
    std::uint16_t msop_port = 0, difop_port = 0;
    bool valid = false;  // both addresses parse (the rig loader already checks; kept defensive)
  };
  std::vector<Entry> entries_;
};

}  // namespace armap::bundle
