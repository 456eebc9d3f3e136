#include "armap/robosense/msop_decoder.hpp"

#include <algorithm>
#include <cmath>

#include "armap/robosense/rs16_protocol.hpp"
#include "azimuth_table.hpp"

namespace armap::robosense {

MsopDecoder::MsopDecoder(const MsopDecoderConfig& config, const Rs16Calibration& calibration)
    : config_(config), calibration_(calibration) {
  rebuild_tables();
}

void MsopDecoder::set_calibration(const Rs16Calibration& calibration) {
  if (calibration == calibration_) return;
  calibration_ = calibration;
  rebuild_tables();
}

void MsopDecoder::set_return_mode(config::ReturnMode mode) {
  if (mode == config_.return_mode) return;
  config_.return_mode = mode;
  rebuild_tables();
}

void MsopDecoder::set_rpm(int rpm) {
  if (rpm != 300 && rpm != 600 && rpm != 1200) return;
  if (rpm == config_.rpm) return;
  config_.rpm = rpm;
  rebuild_tables();
}

void MsopDecoder::rebuild_tables() {
  // rs_driver block_az_diff = round(36000 * rps * 55.5 us): 20 at 600 rpm (sensors.md §1.3).
  const double per_sequence = 36000.0 * (config_.rpm / 60.0) * 55.5e-6;
  const auto seq_step = static_cast<std::uint16_t>(std::lround(per_sequence));
  theoretical_step_cdeg_ = static_cast<std::uint16_t>(dual_return() ? seq_step : 2 * seq_step);

  const double lsb = calibration_.distance_lsb_m;
  lsb_m_ = static_cast<float>(lsb);
  const double lo = std::max(1.0, std::ceil(config_.range_min_m / lsb - 1e-9));
  const double hi = std::min(static_cast<double>(kNoReturn - 1), std::floor(config_.range_max_m / lsb + 1e-9));
  raw_min_ = static_cast<std::uint16_t>(std::min(lo, static_cast<double>(kNoReturn - 1)));
  raw_max_ = static_cast<std::uint16_t>(std::max(hi, 0.0));
  if (raw_max_ < raw_min_) raw_max_ = static_cast<std::uint16_t>(raw_min_ - 1);  // empty window

  const std::int32_t block_ns = block_duration_ns();
  for (int c = 0; c < kChannelsPerBlock; ++c) {
    const auto i = static_cast<std::size_t>(c);
    const int laser = c % kLasers;
    const int second = c / kLasers;
    const double w = calibration_.vertical_rad[static_cast<std::size_t>(laser)];
    cos_w_[i] = static_cast<float>(std::cos(w));
    sin_w_[i] = static_cast<float>(std::sin(w));
    ring_[i] = calibration_.ring[static_cast<std::size_t>(laser)];
    // Single return: channels 16..31 are the next firing sequence. Dual: the same sequence's
    // second return.
    firing_ns_[i] = kLaserFiringStepNs * laser + (dual_return() ? 0 : kSequenceNs * second);
    return_index_[i] = static_cast<std::uint8_t>(dual_return() ? second : 0);
    interp_q16_[i] = static_cast<std::int32_t>(
        std::lround(static_cast<double>(firing_ns_[i]) * 65536.0 / static_cast<double>(block_ns)));
  }
}

MsopCheck MsopDecoder::inspect(std::span<const std::uint8_t> bytes, MsopPacket& out) const {
  const MsopCheck check = parse_msop_header(bytes, out.header);
  if (!check.ok()) return check;
  out.bytes = bytes.data();
  const std::int32_t block_ns = block_duration_ns();
  std::int32_t t_ns = 0;
  for (int b = 0; b < kBlocksPerPacket; ++b) {
    const auto i = static_cast<std::size_t>(b);
    out.block_offset_ns[i] = t_ns;
    if (b + 1 == kBlocksPerPacket) {
      out.block_step_cdeg[i] = theoretical_step_cdeg_;
      break;
    }
    int step = out.header.azimuth_cdeg[i + 1] - out.header.azimuth_cdeg[i];
    if (step < 0) step += kAzimuthUnitsPerTurn;
    if (step <= kBlindZoneAzimuthStep) {
      out.block_step_cdeg[i] = static_cast<std::uint16_t>(step);
      t_ns += block_ns;
    } else {
      // Blind zone: this block's lasers still fired at the nominal rate; the next block comes
      // when the rotor has swept the gap. parse_msop_header bounds the sweep below one turn, so
      // the offsets stay below one rotation period.
      out.block_step_cdeg[i] = theoretical_step_cdeg_;
      t_ns += static_cast<std::int32_t>(static_cast<std::int64_t>(step) * block_ns / theoretical_step_cdeg_);
    }
  }
  return check;
}

DecodeCounts MsopDecoder::decode_blocks(const MsopPacket& packet, int first_block, int end_block,
                                        TstUs reference_tst_us, LidarPoint* out) const {
  const detail::CosSin* table = detail::azimuth_cos_sin_table();
  const auto base_ns = static_cast<std::int32_t>((packet.header.tst_us - reference_tst_us) * 1000);
  const float rx = static_cast<float>(kLensOffsetRxM);
  const float lsb = lsb_m_;
  const auto raw_min = static_cast<std::uint32_t>(raw_min_);
  const auto raw_span = static_cast<std::uint32_t>(raw_max_ - raw_min_);  // wraps to huge if empty: see below
  const bool empty_window = raw_max_ < raw_min_;
  const std::uint8_t lidar_id = config_.lidar_id;
  std::uint32_t n = 0, no_return = 0;
  for (int b = first_block; b < end_block; ++b) {
    const auto bi = static_cast<std::size_t>(b);
    const std::uint8_t* ch = packet.bytes + kMsopFirstBlockOffset + kBlockSize * bi + kBlockChannelsOffset;
    // 16.16 fixed point, +0.5 to round; at most (35999 + 100) * 65536 < 2^32.
    const std::uint32_t az_q16 = (static_cast<std::uint32_t>(packet.header.azimuth_cdeg[bi]) << 16) + 0x8000U;
    const std::uint32_t step = packet.block_step_cdeg[bi];
    const std::int32_t t0_ns = base_ns + packet.block_offset_ns[bi];
    for (int c = 0; c < kChannelsPerBlock; ++c, ch += kChannelSize) {
      const auto ci = static_cast<std::size_t>(c);
      const std::uint32_t raw = (static_cast<std::uint32_t>(ch[0]) << 8) | ch[1];
      std::uint32_t idx = (az_q16 + step * static_cast<std::uint32_t>(interp_q16_[ci])) >> 16;
      idx -= idx >= kAzimuthUnitsPerTurn ? kAzimuthUnitsPerTurn : 0U;
      const float r = static_cast<float>(raw) * lsb;
      const float h = r * cos_w_[ci] + rx;
      const detail::CosSin cs = table[idx];
      LidarPoint& p = out[n];  // written always, kept only if valid (branch-free compaction)
      p.x = h * cs.cos;
      p.y = -h * cs.sin;
      p.z = r * sin_w_[ci];
      p.intensity = static_cast<float>(ch[2]);
      p.dt_ns = t0_ns + firing_ns_[ci];
      p.ring = ring_[ci];
      p.lidar_id = lidar_id;
      p.return_index = return_index_[ci];
      n += static_cast<std::uint32_t>(raw - raw_min <= raw_span);
      no_return += static_cast<std::uint32_t>(raw == kNoReturn);
    }
  }
  DecodeCounts counts;
  const auto total = static_cast<std::uint32_t>((end_block - first_block) * kChannelsPerBlock);
  counts.points = empty_window ? 0 : n;
  counts.no_return = no_return;
  counts.out_of_range = total - counts.points - no_return;
  return counts;
}

MsopCheck MsopDecoder::decode(std::span<const std::uint8_t> bytes, MsopPacket& packet, LidarPoint* out,
                              DecodeCounts& counts) const {
  const MsopCheck check = inspect(bytes, packet);
  counts = {};
  if (check.ok()) counts = decode_blocks(packet, 0, kBlocksPerPacket, packet.header.tst_us, out);
  return check;
}

}  // namespace armap::robosense
