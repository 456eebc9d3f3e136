// Which of a lidar's streams a UDP datagram belongs to, by port (rig.md: each lidar has its own
// MSOP and DIFOP ports, source port = destination port). Addresses are not required to match, so
// a capture replayed from another host still decodes; the payload check happens in the decoders.
#pragma once

#include <cstdint>

#include "armap/config/rig_config.hpp"
#include "armap/io/udp_frame.hpp"

namespace armap::robosense {

enum class LidarDatagramKind : std::uint8_t { kOther, kMsop, kDifop };

LidarDatagramKind classify_lidar_datagram(const io::UdpView& udp, const config::LidarConfig& lidar);

}  // namespace armap::robosense
