#include "armap/robosense/scan_assembler.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "armap/robosense/rs16_protocol.hpp"

namespace armap::robosense {

ScanAssembler::ScanAssembler(const ScanAssemblerConfig& config) : config_(config) {
  double cdeg = std::fmod(config.cut_azimuth_rad * 18000.0 / std::numbers::pi, 36000.0);
  if (cdeg < 0) cdeg += 36000.0;
  cut_cdeg_ = static_cast<std::uint16_t>(std::lround(cdeg) % kAzimuthUnitsPerTurn);
  const int rpm = config.rpm > 0 ? config.rpm : 600;
  const TstUs rotation_us = 60'000'000 / rpm;
  max_gap_us_ = rotation_us / 2;
  max_scan_us_ = rotation_us * 3 / 2;
  current_.lidar_id = config.lidar_id;
}

std::uint16_t ScanAssembler::relative(std::uint16_t azimuth_cdeg) const {
  const int r = azimuth_cdeg - cut_cdeg_;
  return static_cast<std::uint16_t>(r < 0 ? r + kAzimuthUnitsPerTurn : r);
}

void ScanAssembler::push(const MsopDecoder& decoder, const MsopPacket& packet, const PacketContext& context) {
  step_tolerance_cdeg_ = static_cast<std::uint16_t>(decoder.theoretical_block_step_cdeg() * 3 / 2);
  const TstUs first_block_tst_us = packet.header.tst_us;
  if (open_) {
    const bool time_backwards = first_block_tst_us < last_block_tst_us_;
    const bool long_gap = first_block_tst_us - last_block_tst_us_ > max_gap_us_;
    const bool overlong = first_block_tst_us - current_.stamp_tst_us > max_scan_us_;
    if (context.break_before || time_backwards || long_gap || overlong) {
      current_info_.ended_by_break = true;
      close(false);
    }
  }
  // Azimuth history only counts across packets of one open scan: after a break or finish() the
  // previous block may be from another rotation.
  const bool was_open = open_;
  if (!was_open) have_prev_ = false;
  // The first block past the cut, if the rotor passes it in this packet (at most once: a packet
  // sweeps less than a turn, parse_msop_header checks it).
  std::array<std::uint16_t, kBlocksPerPacket> rel{};
  int cut_block = -1;
  for (int b = 0; b < kBlocksPerPacket; ++b) {
    const auto i = static_cast<std::size_t>(b);
    rel[i] = relative(packet.header.azimuth_cdeg[i]);
    const std::uint16_t before = b == 0 ? prev_rel_ : rel[i - 1];
    if (cut_block < 0 && (b > 0 || have_prev_) && rel[i] < before) cut_block = b;
  }
  const std::uint32_t lost = context.lost_before;
  if (!was_open) {
    open_scan(packet, 0, true);
    current_.lost_packets += lost;
  } else if (lost > 0 && cut_block != 0) {
    current_.lost_packets += lost;  // the rotor had not passed the cut yet when they went missing
  }
  if (cut_block < 0) {
    append(decoder, packet, 0, kBlocksPerPacket, context.nominal_angles);
  } else if (cut_block == 0 && lost > 0) {
    // The missing packets straddle the cut: charge them to the side that is not whole by azimuth.
    const bool old_whole = prev_rel_ + step_tolerance_cdeg_ >= kAzimuthUnitsPerTurn;
    if (!old_whole) current_.lost_packets += lost;
    close(false);
    open_scan(packet, 0, true);
    if (old_whole) current_.lost_packets += lost;
    append(decoder, packet, 0, kBlocksPerPacket, context.nominal_angles);
  } else {
    append(decoder, packet, 0, cut_block, context.nominal_angles);
    close(true);
    open_scan(packet, cut_block, false);
    append(decoder, packet, cut_block, kBlocksPerPacket, context.nominal_angles);
  }
  have_prev_ = true;
  prev_rel_ = rel[kBlocksPerPacket - 1];
  last_block_tst_us_ = packet.header.tst_us + packet.block_offset_ns[kBlocksPerPacket - 1] / 1000;
}

void ScanAssembler::open_scan(const MsopPacket& packet, int block, bool after_discontinuity) {
  open_ = true;
  current_.points.clear();
  current_.lidar_id = config_.lidar_id;
  current_.frame = ScanFrame::kLidar;
  current_.packets = 0;
  current_.lost_packets = 0;
  current_.complete = false;
  current_.stamp_tst_us = packet.header.tst_us + packet.block_offset_ns[static_cast<std::size_t>(block)] / 1000;
  current_info_ = ScanInfo{};
  const std::uint16_t az = packet.header.azimuth_cdeg[static_cast<std::size_t>(block)];
  current_info_.first_azimuth_cdeg = az;
  current_info_.started_at_cut = !after_discontinuity || relative(az) < step_tolerance_cdeg_;
}

void ScanAssembler::append(const MsopDecoder& decoder, const MsopPacket& packet, int first, int end, bool nominal) {
  if (end <= first) return;
  const std::size_t n = current_.points.size();
  current_.points.resize(n + static_cast<std::size_t>(end - first) * kChannelsPerBlock);
  const DecodeCounts c = decoder.decode_blocks(packet, first, end, current_.stamp_tst_us, current_.points.data() + n);
  current_.points.resize(n + c.points);
  current_.packets += 1;
  current_info_.blocks += static_cast<std::uint32_t>(end - first);
  current_info_.no_return += c.no_return;
  current_info_.out_of_range += c.out_of_range;
  current_info_.nominal_angle_packets += nominal ? 1U : 0U;
  current_info_.last_azimuth_cdeg = packet.header.azimuth_cdeg[static_cast<std::size_t>(end - 1)];
}

void ScanAssembler::close(bool at_cut) {
  if (!open_) return;
  open_ = false;
  current_info_.ended_at_cut =
      at_cut || relative(current_info_.last_azimuth_cdeg) + step_tolerance_cdeg_ >= kAzimuthUnitsPerTurn;
  current_.complete = current_info_.started_at_cut && current_info_.ended_at_cut && current_.lost_packets == 0;
  if (ready_count_ == kMaxReady) {
    // The caller is not taking scans: drop the oldest rather than grow without bound.
    std::rotate(ready_.begin(), ready_.begin() + 1, ready_.end());
    std::rotate(ready_info_.begin(), ready_info_.begin() + 1, ready_info_.end());
    --ready_count_;
    ++dropped_scans_;
  }
  std::swap(current_, ready_[ready_count_]);
  ready_info_[ready_count_] = current_info_;
  ++ready_count_;
  current_.points.clear();
}

void ScanAssembler::finish() { close(false); }

void ScanAssembler::reset() {
  open_ = false;
  current_.points.clear();
  have_prev_ = false;
}

bool ScanAssembler::take(Scan& out, ScanInfo* info) {
  if (ready_count_ == 0) return false;
  std::swap(out, ready_[0]);
  if (info) *info = ready_info_[0];
  // The caller's old buffer now sits in slot 0; move it behind the ready ones for reuse.
  std::rotate(ready_.begin(), ready_.begin() + 1, ready_.begin() + static_cast<std::ptrdiff_t>(ready_count_));
  std::rotate(ready_info_.begin(), ready_info_.begin() + 1,
              ready_info_.begin() + static_cast<std::ptrdiff_t>(ready_count_));
  --ready_count_;
  return true;
}

}  // namespace armap::robosense
