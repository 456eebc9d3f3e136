// The MTi-3 in SendLatest mode (rig.md "IMU behaviour", sensors.md §2.4-2.5): internal samples
// on the IMU's own clock, one MTData2 message per SYNC_IN pulse carrying the latest of them.
#include "armap/sim/sensors/mti3_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "armap/types/pose.hpp"
#include "mti3_clock.hpp"

namespace armap::sim {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kSampleTimeFineHz = 10'000.0;
constexpr int kBitsPerUartByte = 10;  // 8N1: start + 8 data + stop

Eigen::Vector3d normal3(Random& rng, double sigma) {
  const double x = rng.normal(), y = rng.normal(), z = rng.normal();
  return Eigen::Vector3d(x, y, z) * sigma;
}

std::array<float, 3> to_float3(const Eigen::Vector3d& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}

}  // namespace

Mti3Simulator::Mti3Simulator(const Mti3SimConfig& config, const OperatorTrajectory& trajectory, std::uint64_t seed)
    : config_(config), trajectory_(trajectory), rng_(seed, "mti3") {
  // Turn-on biases, then the clock's wander; the phase is set at the first pulse (start()).
  gyro_bias_ = normal3(rng_, config_.noise.gyro_bias_sigma);
  accel_bias_ = normal3(rng_, config_.noise.accel_bias_sigma);
  wander_period_s_ = rng_.uniform(300.0, 900.0);
  wander_phase_rad_ = rng_.uniform(0.0, kTwoPi);
  packet_counter_ = config_.packet_counter_at_start;
}

void Mti3Simulator::start(const std::vector<TstUs>& pulse_tst_us, TstUs tst_origin_us) {
  started_ = true;
  const double period_s = 1.0 / config_.internal_rate_hz;
  // Phase: where the sample grid stands at the first pulse, as a fraction of a sample period.
  double target_fraction = rng_.uniform();
  if (config_.initial_phase_margin >= 0.0) {
    const double margin = config_.initial_phase_margin * rng_.uniform();
    target_fraction = config_.clock_drift_ppm >= 0.0 ? 1.0 - margin : margin;
  }
  if (!pulse_tst_us.empty()) {
    const double t0 = tst_to_seconds(pulse_tst_us.front() - tst_origin_us);
    const detail::ImuClock no_phase(0.0, config_.clock_drift_ppm, config_.clock_wander_ppm, wander_period_s_,
                                    wander_phase_rad_);
    const double samples_at_t0 = no_phase.advance(t0) / period_s;
    double frac = target_fraction - (samples_at_t0 - std::floor(samples_at_t0));
    frac -= std::floor(frac);
    tau0_s_ = frac * period_s;
  } else {
    tau0_s_ = target_fraction * period_s;
  }
  // Corrupt messages: distinct ordinals among this call's pulses.
  const auto n = static_cast<std::uint64_t>(pulse_tst_us.size());
  const auto want = static_cast<std::uint64_t>(std::max(0, config_.corrupt_messages));
  while (corrupt_ordinals_.size() < std::min(want, n)) {
    const std::uint64_t k = rng_.below(n);
    if (std::find(corrupt_ordinals_.begin(), corrupt_ordinals_.end(), k) == corrupt_ordinals_.end())
      corrupt_ordinals_.push_back(k);
  }
  std::sort(corrupt_ordinals_.begin(), corrupt_ordinals_.end());
}

void Mti3Simulator::advance_biases_to(std::uint64_t sample_index) {
  // Random walk, one step per internal sample (skipped ones too, the IMU computed them).
  const double sqrt_dt = std::sqrt(1.0 / config_.internal_rate_hz);
  for (; bias_sample_index_ < sample_index; ++bias_sample_index_) {
    gyro_bias_ += normal3(rng_, config_.noise.gyro_bias_walk * sqrt_dt);
    accel_bias_ += normal3(rng_, config_.noise.accel_bias_walk * sqrt_dt);
  }
}

void Mti3Simulator::run(const std::vector<TstUs>& pulse_tst_us, TstUs tst_origin_us,
                        const std::function<void(const SerialChunk&)>& sink) {
  if (!started_) start(pulse_tst_us, tst_origin_us);
  const double period_s = 1.0 / config_.internal_rate_hz;
  const detail::ImuClock clock(tau0_s_, config_.clock_drift_ppm, config_.clock_wander_ppm, wander_period_s_,
                               wander_phase_rad_);
  const double byte_us = 1e6 * kBitsPerUartByte / config_.baud;
  const double white_gyro = config_.noise.gyro_noise_density * std::sqrt(config_.internal_rate_hz);
  const double white_accel = config_.noise.accel_noise_density * std::sqrt(config_.internal_rate_hz);
  const Eigen::Quaterniond yaw_ref(Eigen::AngleAxisd(config_.yaw_offset_rad, Eigen::Vector3d::UnitZ()));
  const double garbage_per_s = config_.garbage_bursts_per_minute / 60.0;

  for (const TstUs pulse_us : pulse_tst_us) {
    const double t_pulse_s = tst_to_seconds(pulse_us - tst_origin_us);
    // The latest internal sample: the last grid point of the IMU clock at or before the pulse.
    const double samples = std::floor(clock.tau(t_pulse_s) / period_s);
    const auto index = static_cast<std::uint64_t>(std::max(0.0, samples));
    Mti3MessageTruth truth;
    truth.pulse_tst_us = pulse_us;
    truth.sample_index = index;
    const bool repeat = have_last_sample_ && index == last_sample_index_;
    if (repeat) {
      ++repeats_;
    } else {
      if (have_last_sample_ && index > last_sample_index_ + 1) skips_ += index - last_sample_index_ - 1;
      advance_biases_to(index);
      // The sample's true time, and what the IMU estimated then.
      const double t_s = clock.t_of_tau(static_cast<double>(index) * period_s);
      const Kinematics k = trajectory_.kinematics(t_s);
      Eigen::Quaterniond q =
          yaw_ref * k.T_world_base.rotation() * so3_exp(normal3(rng_, config_.noise.orientation_noise_rad));
      q.normalize();
      if (q.w() < 0) q.coeffs() = -q.coeffs();
      const Eigen::Vector3d acc = k.specific_force_base + accel_bias_ + normal3(rng_, white_accel);
      const Eigen::Vector3d gyro = k.omega_base + gyro_bias_ + normal3(rng_, white_gyro);
      Mti3Sample s;
      s.sample_time_fine = static_cast<std::uint32_t>(
          config_.sample_time_fine_at_start +
          static_cast<std::uint64_t>(std::llround(static_cast<double>(index) * period_s * kSampleTimeFineHz)));
      s.quaternion_wxyz = {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
                           static_cast<float>(q.z())};
      s.acceleration_m_s2 = to_float3(acc);
      s.rate_of_turn_rad_s = to_float3(gyro);
      // Self test passed, filter valid, and the SyncIn marker: this output was made by a pulse
      // on SYNC_IN (bit 21, xsstatusflag.h). Nothing else: no GNSS (bit 2), no clock-bias
      // estimation (bit 6), no clipping at walking dynamics.
      s.status_word = kStatusSelfTestOk | kStatusOrientationValid | kStatusSyncInMarker;
      last_sample_ = s;
      last_sample_index_ = index;
      have_last_sample_ = true;
      truth.sample_t_s = t_s;
    }
    if (repeat) truth.sample_t_s = truth_.back().sample_t_s;
    truth.repeated = repeat;
    truth.gyro_bias = gyro_bias_;
    truth.accel_bias = accel_bias_;
    truth.sample_time_fine = last_sample_.sample_time_fine;

    Mti3Sample s = last_sample_;
    s.packet_counter = packet_counter_++;
    truth.packet_counter = s.packet_counter;
    SerialChunk chunk;
    chunk.bytes = xbus_frame(kXbusMidMtData2, encode_mtdata2_payload(s));
    const std::uint64_t ordinal = messages_started_++;
    if (std::binary_search(corrupt_ordinals_.begin(), corrupt_ordinals_.end(), ordinal)) {
      // A payload byte (after FA FF MID LEN, before the checksum) gets a different value.
      const std::size_t pos = 4 + static_cast<std::size_t>(rng_.below(chunk.bytes.size() - 5));
      chunk.bytes[pos] ^= static_cast<std::uint8_t>(1 + rng_.below(255));
      truth.corrupted = true;
    }
    const double start_us = std::max(static_cast<double>(pulse_us) + config_.response_delay_us, uart_free_us_);
    chunk.start_tst_us = static_cast<TstUs>(std::ceil(start_us));
    uart_free_us_ = static_cast<double>(chunk.start_tst_us) + byte_us * static_cast<double>(chunk.bytes.size());
    truth.start_tst_us = chunk.start_tst_us;
    truth_.push_back(truth);
    sink(chunk);

    const double dt_s = last_pulse_tst_us_ ? tst_to_seconds(pulse_us - last_pulse_tst_us_) : 0.01;
    last_pulse_tst_us_ = pulse_us;
    if (garbage_per_s > 0.0 && rng_.chance(garbage_per_s * dt_s)) {
      SerialChunk junk;
      const auto n = static_cast<std::size_t>(1 + rng_.below(24));
      junk.bytes.resize(n);
      for (auto& b : junk.bytes) b = static_cast<std::uint8_t>(rng_.below(256));
      if (rng_.chance(0.5)) junk.bytes[static_cast<std::size_t>(rng_.below(n))] = 0xFA;
      for (std::size_t i = 0; i + 1 < n; ++i)
        if (junk.bytes[i] == 0xFA && junk.bytes[i + 1] == 0xFF) junk.bytes[i + 1] = 0xFE;
      junk.start_tst_us = static_cast<TstUs>(std::ceil(uart_free_us_ + rng_.uniform(50.0, 500.0)));
      uart_free_us_ = static_cast<double>(junk.start_tst_us) + byte_us * static_cast<double>(n);
      ++garbage_bursts_;
      sink(junk);
    }
  }
}

}  // namespace armap::sim
