// RS-16 MSOP payload -> points in the lidar frame with per-point time (sensors.md §1.2-1.4).
//
// Pure and allocation-free: the tables (cos/sin per 0.01 deg of azimuth, shared by every decoder;
// per-channel vertical cos/sin, ring, firing offset and interpolation weight) are built when the
// calibration or mode changes, and decode_blocks() only reads bytes and writes points.
//
// Per point (single return, block b, channel c, laser c % 16, sequence c / 16):
//   t  = header time + block offset(b) + 2.8 us * laser + 55.5 us * sequence
//   az = az(b) + step(b) * (firing offset / 111 us), rounded to 0.01 deg,
//        step(b) = az(b+1) - az(b), except for the last block and when that step exceeds 1 deg
//        (FOV blind zone), where the theoretical step (0.4 deg at 600 rpm) is used (§1.3).
//   x = (d cos w + Rx) cos az, y = -(d cos w + Rx) sin az, z = d sin w, Rx = 0.03825 m (§1.4).
// Dual return: one firing sequence per block (55.5 us); channels 0..15 first return, 16..31
// second return of the same lasers at the same time and azimuth (§1.2, §1.3).
// Block offsets are 111 us (55.5 us dual) per block; across a blind-zone gap the block after it
// is placed by the time the rotor needs to sweep the gap at the nominal speed.
// Returns with distance 0xFFFF (no return) or outside [range_min_m, range_max_m] are not emitted.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "armap/config/rig_config.hpp"
#include "armap/types/point.hpp"
#include "armap/robosense/msop_packet.hpp"
#include "armap/robosense/rs16_calibration.hpp"
#include "armap/robosense/rs16_protocol.hpp"

namespace armap::robosense {

struct MsopDecoderConfig {
  config::ReturnMode return_mode = config::ReturnMode::kStrongest;
  int rpm = 600;  // for the theoretical azimuth step and blind-zone timing
  double range_min_m = 0.4;
  double range_max_m = 150.0;
  std::uint8_t lidar_id = 0;  // copied into every point (index of the lidar in the rig file)
};

// An accepted packet: its bytes (not owned), header and per-block timing.
struct MsopPacket {
  const std::uint8_t* bytes = nullptr;
  MsopHeader header;
  std::array<std::int32_t, 12> block_offset_ns{};   // block's first firing after header time
  std::array<std::uint16_t, 12> block_step_cdeg{};  // azimuth step used for interpolation
};

struct DecodeCounts {
  std::uint32_t points = 0;        // written
  std::uint32_t no_return = 0;     // distance 0xFFFF
  std::uint32_t out_of_range = 0;  // a return outside [range_min_m, range_max_m]
};

class MsopDecoder {
 public:
  MsopDecoder(const MsopDecoderConfig& config, const Rs16Calibration& calibration);

  void set_calibration(const Rs16Calibration& calibration);
  void set_return_mode(config::ReturnMode mode);
  void set_rpm(int rpm);  // ignored unless 300, 600 or 1200 (the RS-16's speeds)

  const MsopDecoderConfig& config() const { return config_; }
  const Rs16Calibration& calibration() const { return calibration_; }
  bool dual_return() const { return config_.return_mode == config::ReturnMode::kDual; }
  std::int32_t block_duration_ns() const { return dual_return() ? kSequenceNs : 2 * kSequenceNs; }
  // Azimuth advance of one block at the nominal speed, 0.01 deg (40 single / 20 dual at 600 rpm).
  std::uint16_t theoretical_block_step_cdeg() const { return theoretical_step_cdeg_; }

  // Validates (parse_msop_header) and computes the block timing. No points yet.
  MsopCheck inspect(std::span<const std::uint8_t> bytes, MsopPacket& out) const;

  // Points of blocks [first_block, end_block) into `out` (room for 32 per block), times relative to
  // `reference_tst_us`: dt_ns = (header time - reference) * 1000 + block offset + firing offset.
  // The caller keeps |header time - reference| small enough for int32 ns (the assembler does).
  DecodeCounts decode_blocks(const MsopPacket& packet, int first_block, int end_block, TstUs reference_tst_us,
                             LidarPoint* out) const;

  // inspect() + decode_blocks(0, 12) relative to the header time; `out` holds 384 points.
  MsopCheck decode(std::span<const std::uint8_t> bytes, MsopPacket& packet, LidarPoint* out,
                   DecodeCounts& counts) const;

 private:
  void rebuild_tables();

  MsopDecoderConfig config_;
  Rs16Calibration calibration_;
  std::uint16_t theoretical_step_cdeg_ = 40;
  std::uint16_t raw_min_ = 0, raw_max_ = 0;  // accepted distance codes, inclusive
  float lsb_m_ = 0.005f;
  // Per channel 0..31 (layout of the current return mode).
  std::array<float, 32> cos_w_{}, sin_w_{};
  std::array<std::int32_t, 32> firing_ns_{};
  std::array<std::int32_t, 32> interp_q16_{};  // firing offset / block duration, 16.16 fixed point
  std::array<std::uint16_t, 32> ring_{};
  std::array<std::uint8_t, 32> return_index_{};
};

}  // namespace armap::robosense
