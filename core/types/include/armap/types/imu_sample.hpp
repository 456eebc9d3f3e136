// One MTData2 sample of the IMU, stamped in TST.
#pragma once

#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "armap/types/time.hpp"

namespace armap {

struct ImuSample {
  TstUs tst_us = 0;                                      // when the sample was taken, on the time server's clock
  HostNs host_ns = 0;                                    // when its bytes reached the host (diagnostics)
  Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();  // RateOfTurn, base frame
  Eigen::Vector3d accel_m_s2 = Eigen::Vector3d::Zero();  // specific force, base frame (includes gravity)
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // the AHRS's own estimate
  std::uint32_t sample_time_fine = 0;  // 10 kHz ticks of the IMU's own clock, wraps at 2^32
  std::uint16_t packet_counter = 0;
  std::uint32_t status_word = 0;
};

}  // namespace armap
