// A full rotation of one lidar (or both lidars merged, once odometry has moved them to base).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "armap/types/point.hpp"
#include "armap/types/time.hpp"

namespace armap {

enum class ScanFrame : std::uint8_t { kLidar, kBase };

struct Scan {
  TstUs stamp_tst_us = 0;  // reference time; every point's time is stamp_tst_us + dt_ns
  std::uint8_t lidar_id = 0;
  ScanFrame frame = ScanFrame::kLidar;
  std::vector<LidarPoint> points;
  // Assembly bookkeeping: a rotation cut short by loss, start or stop is flagged, never merged.
  std::uint32_t packets = 0;
  std::uint32_t lost_packets = 0;
  bool complete = false;
};

// Bit i of a lidar mask selects rig lidar i (OdometryParams::lidar_mask, armap-odom --lidars);
// no mask selects an id of 32 or more.
constexpr bool lidar_in_mask(std::uint32_t mask, std::size_t lidar_id) {
  return lidar_id < 32 && ((mask >> lidar_id) & 1u) != 0;
}

}  // namespace armap
