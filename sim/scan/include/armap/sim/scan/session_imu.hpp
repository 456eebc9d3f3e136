// The MTi-3 model of a simulated session: what run_scan_simulation configures its IMU with (the
// seeded clock drift, counters and heading offset, the options' faults, the rig's baud rate), so a
// test can run the session's IMU again and know each message's true sample instant.
#pragma once

#include <cstdint>

#include "armap/config/rig_config.hpp"
#include "armap/sim/sensors/mti3_simulator.hpp"
#include "armap/sim/scan/scan_simulation.hpp"

namespace armap::sim {

Mti3SimConfig imu_config_for(std::uint64_t seed, const ScanSimulationOptions& options, const config::RigConfig& rig);

}  // namespace armap::sim
