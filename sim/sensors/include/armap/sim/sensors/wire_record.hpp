// What the simulated devices put on their wires, before the host clock and latencies are applied.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "armap/types/time.hpp"

namespace armap::sim {

// One UDP datagram a lidar sent.
struct LidarDatagram {
  TstUs sent_tst_us = 0;  // when it left the lidar, time-server time
  std::uint8_t lidar_index = 0;
  bool is_difop = false;
  std::array<std::uint8_t, 1248> payload{};
};

// One classic CAN frame (11-bit id) on the time-server bus.
struct CanWireFrame {
  TstUs tst_us = 0;  // when it was on the bus, time-server time: the end of the frame
                     // (the instant a receiving controller has it; simulate_time_server)
  std::uint16_t id = 0;
  std::uint8_t dlc = 0;
  std::array<std::uint8_t, 8> data{};
  bool host_to_ts = false;  // HOST_CAM_TRIGGER
  bool lost = false;        // dropped before the host saw it (still sent on the bus)
};

// A piece of the IMU's serial byte stream: one Xbus message (or garbage) as sent after a pulse.
struct SerialChunk {
  TstUs start_tst_us = 0;  // when its first byte left the IMU
  std::vector<std::uint8_t> bytes;
};

}  // namespace armap::sim
