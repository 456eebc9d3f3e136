// One simulated RS-16: rotates, fires 16 lasers per firing sequence (2.8 µs apart), casts each
// laser's ray from the sensor pose at that laser's own time (real motion distortion), and emits
// MSOP packets (75 per rotation at 10 Hz) plus a DIFOP every 100 ms.
//
// Timing (sensors.md §1.3): packet k's first firing is at k * kRs16PacketPeriodUs after t = 0
// (header time = that instant rounded to the µs); inside the packet block b starts at
// header + 111.0 b µs and channel c fires at + 2.8 c (c < 16, sequence A, laser c) or
// + 55.5 + 2.8 (c - 16) (sequence B, laser c - 16), exactly rs_driver's formula, so a decoder
// that uses it gets every firing time right. The packet period is 1e6 / 750 µs, not 24 x 55.5:
// the real unit's header times step 1333 / 1334 µs (mean 1333.25) and it sends exactly 75 packets
// per rotation, i.e. 1800 firings per turn at 600 rpm; the 1.3 µs that rs_driver's formula does
// not account for lie between packets, where no field shows them.
// Rotation: azimuth(t) = azimuth_phase_deg + 6 rpm t (degrees, clockwise seen from above,
// §1.4); each laser uses its own azimuth at its own firing time; a block's azimuth field is the
// azimuth of its first firing in 0.01 deg, rounded, mod 36000.
#pragma once

#include <array>
#include <cstdint>
#include <functional>

#include "armap/types/pose.hpp"
#include "armap/types/time.hpp"
#include "armap/sim/world/operator_trajectory.hpp"
#include "armap/sim/common/random.hpp"
#include "armap/sim/world/ray_caster.hpp"
#include "armap/sim/sensors/rs16_packet_encoder.hpp"
#include "armap/sim/sensors/wire_record.hpp"

namespace armap::sim {

inline constexpr double kRs16PacketPeriodUs = 1e6 / 750.0;  // 75 packets per 100 ms rotation
inline constexpr double kRs16BlockDurationUs = 111.0;
inline constexpr double kRs16LaserSpacingUs = 2.8;
inline constexpr double kRs16SequenceBOffsetUs = 55.5;
inline constexpr double kRs16LensOffsetM = 0.03825;  // Rx: lens centre from the rotation axis

// ros_rslidar angle.csv (sensors.md §1.4), by laser index.
inline constexpr std::array<double, 16> kRs16NominalVerticalAnglesDeg = {
    -14.9994, -12.9766, -10.9894, -8.9750, -6.9734, -4.9900, -2.9946, -0.9918,
    14.9860,  12.9630,  10.9756,  8.9960,  6.9945,  5.0113,  2.9803,  1.0133};

// A unit's calibration: the nominal angles plus a seeded error, uniform in +-max_error_deg, on
// the 0.0001 deg grid of the DIFOP field (so what the DIFOP says is exactly what the lasers do).
std::array<double, 16> rs16_unit_vertical_angles_deg(std::uint64_t seed, double max_error_deg = 0.03);

struct Rs16SimConfig {
  std::uint8_t lidar_index = 0;
  Pose3d T_base_lidar_true;                      // true mounting (nominal + seeded error)
  std::array<double, 16> vertical_angles_deg{};  // this unit's calibration (goes into DIFOP)
  double rpm = 600.0;
  double azimuth_phase_deg = 0.0;     // azimuth at t = 0
  double range_noise_sigma_m = 0.01;  // before the 5 mm quantisation
  double range_min_m = 0.4, range_max_m = 150.0;
  // Dropout: a return is lost with probability p0 + (1 - p0) * min(1, (d / d_max)^8), where
  // d_max = range_max_m * sqrt(r / 20) is how far a target of effective reflectivity r (material
  // x incidence factor, RS-16 scale; range_max is the datasheet's 150 m at 20 %) is still seen:
  // received power falls as r / d^2. Indoors only p0 matters; far dark or grazing surfaces fade.
  double dropout_probability = 0.001;     // p0: random no-returns on top of misses
  double reflectivity_noise_sigma = 1.5;  // on the reflectivity byte
  double temperature_c = 45.0;
  double send_delay_us = 60.0;              // last firing of a packet -> datagram on the wire
  std::uint32_t packet_index_at_start = 0;  // MSOP index of packet 0
  double difop_phase_s = 0.0;               // DIFOP j is sent at difop_phase_s + 0.1 j
  Rs16DifopContent difop;                   // addresses, ports, firmware, serial number
  // Test hook, off in every real use: all 32 channels of a block fire (and look) at the block's
  // first firing, so the ground-truth test can show that it notices wrong firing times.
  bool fault_all_lasers_at_block_start = false;
};

class Rs16Simulator {
 public:
  Rs16Simulator(const Rs16SimConfig& config, const OperatorTrajectory& trajectory, const RayCaster& caster,
                std::uint64_t seed);
  // Emits, in order of sending time, every MSOP and DIFOP datagram whose send time falls in
  // [t_begin_s, t_end_s) seconds after the start; tst_origin_us is the TST of t = 0.
  // Every packet draws its noise from a stream of its own (seed, packet number), so consecutive
  // chunks give the same bytes as one call (the orchestrator runs each lidar a second at a time).
  void run(double t_begin_s, double t_end_s, TstUs tst_origin_us,
           const std::function<void(const LidarDatagram&)>& sink);
  std::uint64_t rays_cast() const { return rays_cast_; }
  // Called with the exact (noise-free) world point of every return the unit reports on a static
  // surface (not on a person): what ground_truth/visible_map.ply is made of. Empty: not called.
  void set_static_hit_observer(std::function<void(const Eigen::Vector3d& world_point)> observer) {
    static_hit_observer_ = std::move(observer);
  }
  std::uint64_t returns() const { return returns_; }

  // Send time (µs after t = 0) of MSOP packet k; header time of packet k is k * period rounded.
  std::int64_t msop_send_us(std::int64_t k) const;

 private:
  void emit_msop(std::int64_t k, TstUs tst_origin_us, const std::function<void(const LidarDatagram&)>& sink);
  void emit_difop(std::int64_t j, TstUs tst_origin_us, const std::function<void(const LidarDatagram&)>& sink);

  Rs16SimConfig config_;
  const OperatorTrajectory& trajectory_;
  const RayCaster& caster_;
  Random rng_;
  std::uint64_t stream_seed_ = 0;
  std::uint32_t packet_index_ = 0;
  std::uint64_t rays_cast_ = 0, returns_ = 0;
  std::function<void(const Eigen::Vector3d&)> static_hit_observer_;
  std::array<double, 16> cos_vertical_{}, sin_vertical_{};
  std::array<double, kRs16ChannelsPerBlock> channel_offset_us_{};
  std::array<double, kRs16ChannelsPerBlock> turn_cos_{}, turn_sin_{};  // head turn at each channel
  std::int64_t send_after_header_us_ = 0;
};

}  // namespace armap::sim
