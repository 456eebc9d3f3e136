// A simulated Xsens MTi-3 in measurement state (rig.md "IMU behaviour"): it estimates internally
// at 100 Hz on its own drifting clock and, on every SYNC_IN pulse, sends the latest internal
// sample as one MTData2 message (PacketCounter, SampleTimeFine, Quaternion, Acceleration,
// RateOfTurn, StatusWord; float32), so samples repeat or skip when the clocks slip.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "armap/core/time.hpp"
#include "armap/sim/operator_trajectory.hpp"
#include "armap/sim/random.hpp"
#include "armap/sim/wire_record.hpp"

namespace armap::sim {

struct Mti3NoiseModel {
  // MTi-3 class figures (MTi 1-series datasheet): gyro noise density 0.007 deg/s/sqrt(Hz),
  // in-run gyro bias stability 10 deg/h, accelerometer noise density 120 ug/sqrt(Hz).
  double gyro_noise_density = 0.007 * 3.14159265358979323846 / 180.0;  // rad/s/sqrt(Hz)
  double gyro_bias_sigma = 0.2 * 3.14159265358979323846 / 180.0;       // turn-on bias, rad/s
  double gyro_bias_walk = 1e-5;                                        // rad/s/sqrt(s)
  double accel_noise_density = 120e-6 * 9.80665;                       // m/s^2/sqrt(Hz)
  double accel_bias_sigma = 0.02;                                      // turn-on bias, m/s^2
  double accel_bias_walk = 1e-4;                                       // m/s^2/sqrt(s)
  double orientation_noise_rad = 0.002;
};

struct Mti3SimConfig {
  double internal_rate_hz = 100.0;     // internal estimation rate, on the IMU clock
  double clock_drift_ppm = 30.0;       // IMU clock vs TST
  double clock_wander_ppm = 2.0;       // slow random change of the drift over the run
  std::uint32_t sample_time_fine_at_start = 0;  // SampleTimeFine at t = 0 (wraps at 2^32)
  std::uint16_t packet_counter_at_start = 0;
  double response_delay_us = 250.0;    // pulse edge -> first byte on the UART
  int baud = 115200;
  double garbage_bursts_per_minute = 0.0;  // random non-Xbus bytes between messages
  int corrupt_messages = 0;                // messages sent with one byte flipped (bad checksum)
  Mti3NoiseModel noise;
  double yaw_offset_rad = 0.0;         // AHRS heading reference vs world
};

class Mti3Simulator {
 public:
  Mti3Simulator(const Mti3SimConfig& config, const OperatorTrajectory& trajectory,
                std::uint64_t seed);
  // One message per pulse, in pulse order: pulse_tst_us are the time server's pulse times and
  // tst_origin_us the TST of trajectory time 0.
  void run(const std::vector<TstUs>& pulse_tst_us, TstUs tst_origin_us,
           const std::function<void(const SerialChunk&)>& sink);
  std::uint64_t repeats() const { return repeats_; }
  std::uint64_t skips() const { return skips_; }

 private:
  Mti3SimConfig config_;
  const OperatorTrajectory& trajectory_;
  Random rng_;
  std::uint64_t repeats_ = 0, skips_ = 0;
};

// Xbus framing (sensors.md §2.1): FA FF MID LEN [EXT] DATA CS; extended length when > 254.
std::vector<std::uint8_t> xbus_frame(std::uint8_t mid, const std::vector<std::uint8_t>& payload);

}  // namespace armap::sim
