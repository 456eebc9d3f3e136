// One simulated RS-16: rotates, fires 16 lasers every 55.5 µs (2.8 µs apart), casts each laser's
// ray from the sensor pose at that laser's own time (real motion distortion), and emits MSOP
// packets (75 per rotation at 10 Hz) plus a DIFOP every 100 ms.
#pragma once

#include <array>
#include <cstdint>
#include <functional>

#include "armap/core/pose.hpp"
#include "armap/core/time.hpp"
#include "armap/sim/operator_trajectory.hpp"
#include "armap/sim/random.hpp"
#include "armap/sim/ray_caster.hpp"
#include "armap/sim/rs16_packet_encoder.hpp"
#include "armap/sim/wire_record.hpp"

namespace armap::sim {

struct Rs16SimConfig {
  std::uint8_t lidar_index = 0;
  Pose3d T_base_lidar_true;                   // true mounting (nominal + seeded error)
  std::array<double, 16> vertical_angles_deg{};  // this unit's calibration (goes into DIFOP)
  double rpm = 600.0;
  double azimuth_phase_deg = 0.0;             // azimuth at t = 0
  double range_noise_sigma_m = 0.01;          // before the 5 mm quantisation
  double range_min_m = 0.4, range_max_m = 150.0;
  double dropout_probability = 0.001;         // random no-returns on top of misses
  double temperature_c = 45.0;
  Rs16DifopContent difop;                     // addresses, ports, firmware, serial number
};

class Rs16Simulator {
 public:
  Rs16Simulator(const Rs16SimConfig& config, const OperatorTrajectory& trajectory,
                const RayCaster& caster, std::uint64_t seed);
  // Emits, in order of sending time, every MSOP and DIFOP datagram whose send time falls in
  // [t_begin_s, t_end_s) seconds after the start; tst_origin_us is the TST of t = 0.
  void run(double t_begin_s, double t_end_s, TstUs tst_origin_us,
           const std::function<void(const LidarDatagram&)>& sink);
  std::uint64_t rays_cast() const { return rays_cast_; }

 private:
  Rs16SimConfig config_;
  const OperatorTrajectory& trajectory_;
  const RayCaster& caster_;
  Random rng_;
  std::uint32_t packet_index_ = 0;
  std::uint64_t rays_cast_ = 0;
};

}  // namespace armap::sim
