#include "armap/sim/scan/session_imu.hpp"

#include <numbers>

#include "armap/sim/common/random.hpp"

namespace armap::sim {

Mti3SimConfig imu_config_for(std::uint64_t seed, const ScanSimulationOptions& options, const config::RigConfig& rig) {
  // The draws' order is part of the bundle's bytes: a seed gives the same IMU on every build.
  Mti3SimConfig c;
  Random rng(seed, "imu-config");
  c.clock_drift_ppm = rng.uniform(-150.0, 150.0);
  c.sample_time_fine_at_start = static_cast<std::uint32_t>(rng.next_u64());
  c.packet_counter_at_start = static_cast<std::uint16_t>(rng.below(65536));
  c.garbage_bursts_per_minute = options.imu_garbage_bursts_per_minute;
  c.corrupt_messages = options.imu_corrupt_messages;
  c.yaw_offset_rad = rng.uniform(-std::numbers::pi, std::numbers::pi);
  c.baud = rig.imu.baud;
  return c;
}

}  // namespace armap::sim
