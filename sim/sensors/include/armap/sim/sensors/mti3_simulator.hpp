// A simulated Xsens MTi-3 in measurement state (rig.md "IMU behaviour"): it estimates internally
// at 100 Hz on its own drifting clock and, on every SYNC_IN pulse, sends the latest internal
// sample as one MTData2 message (PacketCounter, SampleTimeFine, Quaternion, Acceleration,
// RateOfTurn, StatusWord; float32), so samples repeat or skip when the clocks slip.
#pragma once

#include <cstdint>
#include <functional>
#include <numbers>
#include <vector>

#include <Eigen/Core>

#include "armap/types/time.hpp"
#include "armap/sim/sensors/mtdata2_encoder.hpp"
#include "armap/sim/world/operator_trajectory.hpp"
#include "armap/sim/common/random.hpp"
#include "armap/sim/sensors/wire_record.hpp"

namespace armap::sim {

struct Mti3NoiseModel {
  // MTi-3 class figures (MTi 1-series datasheet): gyro noise density 0.007 deg/s/sqrt(Hz),
  // in-run gyro bias stability 10 deg/h, accelerometer noise density 120 ug/sqrt(Hz).
  // Per-sample white noise sigma = density * sqrt(internal_rate_hz).
  double gyro_noise_density = 0.007 * std::numbers::pi / 180.0;  // rad/s/sqrt(Hz)
  double gyro_bias_sigma = 0.2 * std::numbers::pi / 180.0;       // turn-on bias, rad/s
  double gyro_bias_walk = 1e-5;                                  // rad/s/sqrt(s)
  double accel_noise_density = 120e-6 * 9.80665;                 // m/s^2/sqrt(Hz)
  double accel_bias_sigma = 0.02;                                // turn-on bias, m/s^2
  double accel_bias_walk = 1e-4;                                 // m/s^2/sqrt(s)
  double orientation_noise_rad = 0.002;                          // white, per axis, on the AHRS quaternion
};

struct Mti3SimConfig {
  double internal_rate_hz = 100.0;  // internal estimation rate, on the IMU clock
  // IMU clock vs TST. 100 ppm (a plain crystal's tolerance) slips one 10 ms sample every 100 s;
  // with the seeded phase below the first slip comes within the first ~5 s, so a 60-180 s run
  // has one or two. Positive: the IMU clock runs fast, samples skip; negative: they repeat.
  double clock_drift_ppm = 100.0;
  double clock_wander_ppm = 2.0;  // slow sinusoidal change of the drift (period 300-900 s, seeded)
  // The internal sample grid starts, at the first pulse, this close (fraction of a sample period,
  // times a seeded uniform factor) to the edge that the drift moves it across. < 0: phase uniform.
  double initial_phase_margin = 0.05;
  std::uint32_t sample_time_fine_at_start = 0;  // SampleTimeFine at t = 0 (wraps at 2^32)
  std::uint16_t packet_counter_at_start = 0;
  double response_delay_us = 250.0;        // pulse edge -> first byte on the UART
  int baud = 115200;                       // 8N1: 10 bits per byte
  double garbage_bursts_per_minute = 0.0;  // random non-Xbus bytes between messages
  int corrupt_messages = 0;                // messages sent with one byte changed (bad checksum)
  Mti3NoiseModel noise;
  double yaw_offset_rad = 0.0;  // AHRS heading reference vs world
};

// What the simulator knows about each message it sent (ground truth for tests and the bundle).
struct Mti3MessageTruth {
  TstUs pulse_tst_us = 0;
  TstUs start_tst_us = 0;  // first byte on the UART
  std::uint16_t packet_counter = 0;
  std::uint64_t sample_index = 0;  // internal sample number since t = 0
  std::uint32_t sample_time_fine = 0;
  double sample_t_s = 0.0;                               // trajectory time at which the internal sample was taken
  bool repeated = false;                                 // same sample as the previous message
  bool corrupted = false;                                // sent with a bad checksum
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();   // rad/s, in this sample
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();  // m/s^2
};

class Mti3Simulator {
 public:
  Mti3Simulator(const Mti3SimConfig& config, const OperatorTrajectory& trajectory, std::uint64_t seed);
  // One message per pulse, in pulse order: pulse_tst_us are the time server's pulse times and
  // tst_origin_us the TST of trajectory time 0. May be called again with the following pulses.
  //
  // Serial timing: a message takes (payload + 5) * 10 / baud s (73 B: 6.3 ms at 115200). It starts
  // response_delay_us after its pulse or, if the UART is still sending the previous message or a
  // garbage burst, right after that (the MTi queues its output; at 100 Hz and 73 B it never has
  // to). Garbage bursts (1-24 random bytes, half of them with a 0xFA in them, never the pair FA FF,
  // so they cannot open a false frame) follow a message at garbage_bursts_per_minute, drawn per
  // pulse. The corrupt_messages messages are chosen, seeded and uniformly, among the pulses of the
  // first call; each has one payload byte replaced by a different value, so only its checksum
  // fails while its framing stays intact.
  // StatusWord: bit 0 self test ok, bit 1 orientation valid, bit 21 SyncIn marker (the output was
  // triggered by a SYNC_IN pulse, xsstatusflag.h); no GNSS, clock-bias, clipping or filter-mode
  // bits (an MTi-3 AHRS at walking dynamics sets none of them).
  // Samples: SampleTimeFine = sample_time_fine_at_start + n * 10000 / internal_rate_hz for
  // internal sample n (n = 0 at the grid point at or before t = 0); its true time is where the
  // IMU clock reads n / internal_rate_hz; the quaternion is Rz(yaw_offset) * R_world_base * noise,
  // acceleration the base-frame specific force + bias + noise, rate of turn omega_base + bias +
  // noise, all evaluated at that true time. A repeated sample is resent bit for bit (only the
  // PacketCounter advances).
  void run(const std::vector<TstUs>& pulse_tst_us, TstUs tst_origin_us,
           const std::function<void(const SerialChunk&)>& sink);
  // Messages that resent the previous message's sample.
  std::uint64_t repeats() const { return repeats_; }
  // Internal samples that were never sent (a message jumped over them).
  std::uint64_t skips() const { return skips_; }
  std::uint64_t messages() const { return truth_.size(); }
  std::uint64_t garbage_bursts() const { return garbage_bursts_; }
  const std::vector<Mti3MessageTruth>& truth() const { return truth_; }
  Eigen::Vector3d gyro_bias() const { return gyro_bias_; }

 private:
  void start(const std::vector<TstUs>& pulse_tst_us, TstUs tst_origin_us);
  void advance_biases_to(std::uint64_t sample_index);

  Mti3SimConfig config_;
  const OperatorTrajectory& trajectory_;
  Random rng_;
  std::uint64_t repeats_ = 0, skips_ = 0, garbage_bursts_ = 0;
  std::vector<Mti3MessageTruth> truth_;
  Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero(), accel_bias_ = Eigen::Vector3d::Zero();
  bool started_ = false;
  double tau0_s_ = 0.0, wander_period_s_ = 600.0, wander_phase_rad_ = 0.0;
  std::uint64_t bias_sample_index_ = 0;  // biases are those of this internal sample
  bool have_last_sample_ = false;
  std::uint64_t last_sample_index_ = 0;
  Mti3Sample last_sample_;  // the latest sent sample, for repeats
  std::uint16_t packet_counter_ = 0;
  std::uint64_t messages_started_ = 0;
  std::vector<std::uint64_t> corrupt_ordinals_;  // sorted message ordinals to corrupt
  double uart_free_us_ = -1e300;                 // TST (us, double) when the UART is idle again
  TstUs last_pulse_tst_us_ = 0;
};

// Xbus framing (sensors.md §2.1): FA FF MID LEN [EXT] DATA CS; extended length when > 254.
std::vector<std::uint8_t> xbus_frame(std::uint8_t mid, const std::vector<std::uint8_t>& payload);

}  // namespace armap::sim
