// RS-16 simulation: per-laser firing times and rays, ranges and reflectivities, MSOP and DIFOP
// packets in sending order (timing model in rs16_simulator.hpp, layouts in sensors.md §1.2-1.5).
#include "armap/sim/sensors/rs16_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Core>

namespace armap::sim {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
// Reflectivity at which range_max_m is the detection limit (RS-16 datasheet: 150 m at 20 %).
constexpr double kRangeSpecReflectivity = 20.0;
constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ULL;

// A pose as a 3x4 matrix, so that two of them can be blended linearly.
struct Rigid {
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
};

std::int64_t floor_to_second_us(std::int64_t tst_us) {
  std::int64_t s = tst_us / kUsPerSecond;
  if (tst_us % kUsPerSecond < 0) --s;
  return s * kUsPerSecond;
}

// What the real unit writes into the reflectivity byte of a 0xFFFF channel: a noise-floor value,
// half the time 1 and otherwise a short tail (real capture: 1 in 49 %, 2..12 in the rest).
std::uint8_t no_return_reflectivity(Random& rng) {
  if (rng.chance(0.5)) return 1;
  const double tail = -3.5 * std::log1p(-rng.uniform());
  return static_cast<std::uint8_t>(2 + std::min(18.0, std::floor(tail)));
}

}  // namespace

std::array<double, 16> rs16_unit_vertical_angles_deg(std::uint64_t seed, double max_error_deg) {
  Random rng(seed, "rs16-vertical-angles");
  std::array<double, 16> out{};
  for (std::size_t i = 0; i < 16; ++i) {
    const double a = kRs16NominalVerticalAnglesDeg[i] + rng.uniform(-max_error_deg, max_error_deg);
    out[i] = std::round(a * 1e4) / 1e4;
  }
  return out;
}

Rs16Simulator::Rs16Simulator(const Rs16SimConfig& config, const OperatorTrajectory& trajectory, const RayCaster& caster,
                             std::uint64_t seed)
    : config_(config),
      trajectory_(trajectory),
      caster_(caster),
      rng_(seed, "rs16"),
      packet_index_(config.packet_index_at_start) {
  stream_seed_ = rng_.next_u64();
  for (std::size_t l = 0; l < 16; ++l) {
    cos_vertical_[l] = std::cos(config_.vertical_angles_deg[l] * kDegToRad);
    sin_vertical_[l] = std::sin(config_.vertical_angles_deg[l] * kDegToRad);
  }
  for (std::size_t c = 0; c < kRs16ChannelsPerBlock; ++c) {
    channel_offset_us_[c] = c < 16 ? kRs16LaserSpacingUs * static_cast<double>(c)
                                   : kRs16SequenceBOffsetUs + kRs16LaserSpacingUs * static_cast<double>(c - 16);
  }
  const double deg_per_us = 6.0 * config_.rpm * 1e-6;
  for (std::size_t c = 0; c < kRs16ChannelsPerBlock; ++c) {
    turn_cos_[c] = std::cos(deg_per_us * channel_offset_us_[c] * kDegToRad);
    turn_sin_[c] = std::sin(deg_per_us * channel_offset_us_[c] * kDegToRad);
  }
  const double last_firing_us = kRs16BlockDurationUs * (kRs16BlocksPerPacket - 1) + channel_offset_us_.back();
  send_after_header_us_ = std::llround(last_firing_us + config_.send_delay_us);
}

std::int64_t Rs16Simulator::msop_send_us(std::int64_t k) const {
  return std::llround(static_cast<double>(k) * kRs16PacketPeriodUs) + send_after_header_us_;
}

void Rs16Simulator::run(double t_begin_s, double t_end_s, TstUs tst_origin_us,
                        const std::function<void(const LidarDatagram&)>& sink) {
  const std::int64_t begin_us = seconds_to_tst(t_begin_s), end_us = seconds_to_tst(t_end_s);
  std::int64_t k = std::max<std::int64_t>(
      0, static_cast<std::int64_t>(
             std::floor(static_cast<double>(begin_us - send_after_header_us_) / kRs16PacketPeriodUs)) -
             1);
  while (msop_send_us(k) < begin_us) ++k;
  auto difop_send_us = [&](std::int64_t j) {
    return seconds_to_tst(config_.difop_phase_s + 0.1 * static_cast<double>(j));
  };
  std::int64_t j =
      std::max<std::int64_t>(0, static_cast<std::int64_t>(std::floor((t_begin_s - config_.difop_phase_s) / 0.1)) - 1);
  while (difop_send_us(j) < begin_us) ++j;
  // Merge the two streams by send time.
  for (;;) {
    const std::int64_t m = msop_send_us(k), d = difop_send_us(j);
    if (std::min(m, d) >= end_us) break;
    if (d <= m) {
      emit_difop(j++, tst_origin_us, sink);
    } else {
      emit_msop(k++, tst_origin_us, sink);
    }
  }
}

void Rs16Simulator::emit_msop(std::int64_t k, TstUs tst_origin_us,
                              const std::function<void(const LidarDatagram&)>& sink) {
  Random rng(stream_seed_ ^ (static_cast<std::uint64_t>(k) * kGolden));
  const std::int64_t header_rel_us = std::llround(static_cast<double>(k) * kRs16PacketPeriodUs);
  Rs16MsopContent content;
  content.header_tst_us = tst_origin_us + header_rel_us;
  content.temperature_c = config_.temperature_c;
  content.packet_index = config_.packet_index_at_start + static_cast<std::uint32_t>(k);

  // T_world_lidar at each block boundary. Evaluating the trajectory per laser would cost more
  // than the ray cast; inside a 111 us block the motion is linear to far below a micrometre
  // (blending two rotation matrices 1e-4 rad apart is off by ~1e-9 rad, and the translation's
  // second-order term a dt^2 / 8 is ~1e-8 m), so each laser blends the block's two end poses.
  std::array<Rigid, kRs16BlocksPerPacket + 1> boundary;
  for (int b = 0; b <= kRs16BlocksPerPacket; ++b) {
    const double t_s = (static_cast<double>(header_rel_us) + kRs16BlockDurationUs * b) * 1e-6;
    const Pose3d T = trajectory_.pose(t_s) * config_.T_base_lidar_true;
    boundary[static_cast<std::size_t>(b)] = {T.rotation_matrix(), T.translation()};
  }

  const double deg_per_us = 6.0 * config_.rpm * 1e-6;
  for (int b = 0; b < kRs16BlocksPerPacket; ++b) {
    const Rigid& p0 = boundary[static_cast<std::size_t>(b)];
    const Rigid& p1 = boundary[static_cast<std::size_t>(b) + 1];
    const Eigen::Matrix3d dR = p1.R - p0.R;
    const Eigen::Vector3d dt = p1.t - p0.t;
    const double block_rel_us = static_cast<double>(header_rel_us) + kRs16BlockDurationUs * b;
    Rs16Block& block = content.blocks[static_cast<std::size_t>(b)];
    const double block_az_deg = config_.azimuth_phase_deg + deg_per_us * block_rel_us;
    std::int64_t az_centi = std::llround(block_az_deg * 100.0) % 36000;
    if (az_centi < 0) az_centi += 36000;
    block.azimuth_centideg = static_cast<std::uint16_t>(az_centi);

    // Each laser's azimuth is the block's plus the head's turn until its firing: one sin/cos per
    // block, the per-channel turn comes from the table (angle addition, exact to rounding).
    const double block_az_rad = std::fmod(block_az_deg, 360.0) * kDegToRad;
    const double cb = std::cos(block_az_rad), sb = std::sin(block_az_rad);
    for (std::size_t c = 0; c < static_cast<std::size_t>(kRs16ChannelsPerBlock); ++c) {
      const std::size_t laser = c % 16;
      const double offset_us = config_.fault_all_lasers_at_block_start ? 0.0 : channel_offset_us_[c];
      const double fire_rel_us = block_rel_us + offset_us;
      const double ca = config_.fault_all_lasers_at_block_start ? cb : cb * turn_cos_[c] - sb * turn_sin_[c];
      const double sa = config_.fault_all_lasers_at_block_start ? sb : sb * turn_cos_[c] + cb * turn_sin_[c];
      // Lidar frame (sensors.md §1.4): lens centre on the rotating head, azimuth clockwise.
      const Eigen::Vector3d origin_l(kRs16LensOffsetM * ca, -kRs16LensOffsetM * sa, 0.0);
      const Eigen::Vector3d dir_l(cos_vertical_[laser] * ca, -cos_vertical_[laser] * sa, sin_vertical_[laser]);
      const double s = offset_us / kRs16BlockDurationUs;
      const Eigen::Matrix3d R = p0.R + s * dR;
      const Eigen::Vector3d origin_w = R * origin_l + p0.t + s * dt;
      const Eigen::Vector3d dir_w = (R * dir_l).normalized();

      Rs16Channel& channel = block.channels[c];
      RayHit hit;
      ++rays_cast_;
      const bool got = caster_.cast(origin_w, dir_w, config_.range_max_m, fire_rel_us * 1e-6, hit);
      if (!got) {
        channel.distance = kRs16NoReturn;
        channel.reflectivity = no_return_reflectivity(rng);
        continue;
      }
      const double cos_incidence = std::clamp(-hit.normal.dot(dir_w), 0.0, 1.0);
      const double reflectivity = hit.reflectivity * (0.3 + 0.7 * cos_incidence);
      // (d / d_max)^8 with d_max^2 = range_max^2 * r / 20, without pow or sqrt.
      const double q = hit.range_m * hit.range_m * kRangeSpecReflectivity /
                       (config_.range_max_m * config_.range_max_m * std::max(reflectivity, 0.01));
      const double fade = std::min(1.0, (q * q) * (q * q));
      const double p_drop = config_.dropout_probability + (1.0 - config_.dropout_probability) * fade;
      const double range_m = hit.range_m + config_.range_noise_sigma_m * rng.normal();
      if (rng.chance(p_drop) || range_m < config_.range_min_m || range_m > config_.range_max_m) {
        channel.distance = kRs16NoReturn;
        channel.reflectivity = no_return_reflectivity(rng);
        continue;
      }
      const long distance = std::lround(range_m / kRs16DistanceLsbM);
      channel.distance = static_cast<std::uint16_t>(std::min(distance, 0xFFFEL));
      const long r = std::lround(reflectivity + config_.reflectivity_noise_sigma * rng.normal());
      channel.reflectivity = static_cast<std::uint8_t>(std::clamp(r, 0L, 255L));
      ++returns_;
      if (static_hit_observer_ && !hit.dynamic) static_hit_observer_(origin_w + hit.range_m * dir_w);
    }
  }
  LidarDatagram out;
  out.sent_tst_us = content.header_tst_us + send_after_header_us_;
  out.lidar_index = config_.lidar_index;
  out.is_difop = false;
  out.payload = encode_msop(content);
  packet_index_ = content.packet_index + 1;
  sink(out);
}

void Rs16Simulator::emit_difop(std::int64_t j, TstUs tst_origin_us,
                               const std::function<void(const LidarDatagram&)>& sink) {
  const TstUs sent_us = tst_origin_us + seconds_to_tst(config_.difop_phase_s + 0.1 * static_cast<double>(j));
  Rs16DifopContent d = config_.difop;
  d.rpm = static_cast<std::uint16_t>(std::lround(config_.rpm));
  d.vertical_angles_deg = config_.vertical_angles_deg;
  d.time_tst_us = sent_us;
  d.gps_status = 0x07;  // PPS valid, GPRMC valid, time synced: the time server feeds both lidars
  d.gprmc = make_gprmc(floor_to_second_us(sent_us));
  d.real_time_rpm = config_.rpm;
  d.temperature_c = config_.temperature_c;
  LidarDatagram out;
  out.sent_tst_us = sent_us;
  out.lidar_index = config_.lidar_index;
  out.is_difop = true;
  out.payload = encode_difop(d);
  sink(out);
}

}  // namespace armap::sim
