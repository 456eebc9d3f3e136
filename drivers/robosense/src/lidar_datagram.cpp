#include "armap/drivers/robosense/lidar_datagram.hpp"

namespace armap::robosense {

LidarDatagramKind classify_lidar_datagram(const io::UdpView& udp, const config::LidarConfig& lidar) {
  if (udp.dst.port == lidar.msop_port) return LidarDatagramKind::kMsop;
  if (udp.dst.port == lidar.difop_port) return LidarDatagramKind::kDifop;
  return LidarDatagramKind::kOther;
}

}  // namespace armap::robosense
