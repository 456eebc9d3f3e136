// How fast a bundle is played: a factor of its recorded pace (0 < x <= 100), or "max" (every record
// as soon as the one before it is out, for measuring how fast the replayer and the daemon can go).
#pragma once

#include <string>

namespace armap::replay {

// Above 100x the 100 Hz IMU pulses would come less than 100 µs apart, closer than the schedule's
// own jitter on a loaded machine; below it every stream still keeps its order.
inline constexpr double kMaxSpeedFactor = 100.0;

struct ReplaySpeed {
  double factor = 1.0;  // recorded seconds per wall second; 0 < factor <= kMaxSpeedFactor; unused when max
  bool max = false;

  static ReplaySpeed times(double factor) { return {factor, false}; }
  static ReplaySpeed as_fast_as_possible() { return {1.0, true}; }
};

// "4x", "0.5x", "max".
std::string to_string(const ReplaySpeed& speed);

}  // namespace armap::replay
