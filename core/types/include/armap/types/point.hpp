// One lidar return as it leaves the drivers and enters odometry.
#pragma once

#include <cstdint>

namespace armap {

struct LidarPoint {
  float x = 0, y = 0, z = 0;      // metres, in the frame named by the container (lidar or base)
  float intensity = 0;            // reflectivity as the sensor reports it (RS-16: 0..255)
  std::int32_t dt_ns = 0;         // time of the firing relative to the owning scan's stamp_tst_us
  std::uint16_t ring = 0;         // 0 = lowest beam
  std::uint8_t lidar_id = 0;      // index of the lidar in the rig file
  std::uint8_t return_index = 0;  // 0 = single/first return, 1 = second return (dual mode)
};

}  // namespace armap
