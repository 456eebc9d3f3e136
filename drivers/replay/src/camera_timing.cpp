#include "armap/replay/camera_timing.hpp"

#include <algorithm>
#include <cmath>

#include "armap/timeserver/ts_messages.hpp"

namespace armap::replay {

CaptureIdUnwrapper::CaptureIdUnwrapper() : unwrapper_(8) {
  unwrapper_.unwrap(0);  // the count starts below the daemon's first id, 1
}

std::uint32_t CaptureIdUnwrapper::full_id(std::uint8_t low_byte) {
  return static_cast<std::uint32_t>(unwrapper_.unwrap(low_byte));
}

std::uint32_t us_since_pps(std::chrono::nanoseconds wall_since_pps, double speed) {
  const double us = static_cast<double>(wall_since_pps.count()) * speed / 1000.0;
  if (!(us > 0)) return 0;
  return static_cast<std::uint32_t>(std::min(std::floor(us), static_cast<double>(timeserver::kMaxUsSincePps)));
}

}  // namespace armap::replay
