// Cuts one lidar's decoded packets into rotations (core Scan) at a configurable azimuth.
//
// Cut: a block belongs to the next rotation once its azimuth, measured from the cut angle, is
// smaller than the previous block's (the rotor passed the cut). Cuts fall between blocks (0.4 deg
// apart at 600 rpm), never inside one; a packet may be split between two scans.
//
// Stamp convention: Scan::stamp_tst_us = time of the first firing of the scan's first block,
// truncated to the microsecond (the block's laser 0, whether or not it returned), so every point's
// dt_ns >= 0 and point time = stamp_tst_us * 1000 + dt_ns (ns).
//
// Completeness: a scan is complete when it starts and ends at the cut and no packet inside it was
// lost. After a discontinuity (stream start, loss across the cut, a break) "at the cut" is decided
// by azimuth: the first block within 1.5 nominal block steps after the cut, the last within 1.5
// steps before it (no block of the rotation can be missing there). A break (counter reset, time
// going backwards, a gap over half a rotation, no cut for 1.5 rotations) closes the open scan;
// nothing is ever merged across one. Loss counted in Scan::lost_packets.
//
// Allocation: scans circulate between the assembler and the caller by swapping (take() swaps the
// caller's Scan in, so its buffer becomes the next scan's); once every buffer has grown to a
// rotation nothing allocates.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "armap/types/scan.hpp"
#include "armap/robosense/msop_decoder.hpp"

namespace armap::robosense {

struct ScanAssemblerConfig {
  std::uint8_t lidar_id = 0;
  double cut_azimuth_rad = 0.0;  // rig: scan_cut_azimuth_deg, in RS-16 azimuth (clockwise from above)
  int rpm = 600;                 // nominal, for the break thresholds
};

// What a Scan does not say about itself.
struct ScanInfo {
  bool started_at_cut = false;
  bool ended_at_cut = false;
  bool ended_by_break = false;  // closed by a discontinuity, not by the cut or finish()
  std::uint16_t first_azimuth_cdeg = 0, last_azimuth_cdeg = 0;
  std::uint32_t blocks = 0;
  std::uint32_t no_return = 0, out_of_range = 0;
  std::uint32_t nominal_angle_packets = 0;  // packets decoded with the rig's nominal angles
};

struct PacketContext {
  std::uint32_t lost_before = 0;  // packets lost between the previous accepted one and this
  bool break_before = false;      // e.g. the packet counter was reset
  bool nominal_angles = false;    // decoded with the fallback angles
};

class ScanAssembler {
 public:
  static constexpr std::size_t kMaxReady = 4;  // a packet closes at most two scans

  explicit ScanAssembler(const ScanAssemblerConfig& config);

  // Decodes `packet` (accepted by decoder.inspect) into the open scan(s).
  void push(const MsopDecoder& decoder, const MsopPacket& packet, const PacketContext& context);
  // End of stream: closes the open scan (complete only if it ended at the cut by azimuth).
  void finish();
  // Drops the open scan and forgets the azimuth history (ready scans stay).
  void reset();

  std::size_t ready() const { return ready_count_; }
  // Scans dropped because the caller let kMaxReady pile up (take() after every push avoids it).
  std::uint64_t dropped_scans() const { return dropped_scans_; }
  // Oldest finished scan into `out` (swapping buffers); false if none.
  bool take(Scan& out, ScanInfo* info = nullptr);

  std::uint16_t cut_azimuth_cdeg() const { return cut_cdeg_; }

 private:
  std::uint16_t relative(std::uint16_t azimuth_cdeg) const;
  void open_scan(const MsopPacket& packet, int block, bool after_discontinuity);
  void append(const MsopDecoder& decoder, const MsopPacket& packet, int first, int end, bool nominal);
  void close(bool at_cut);

  ScanAssemblerConfig config_;
  std::uint16_t cut_cdeg_ = 0;
  std::uint16_t step_tolerance_cdeg_ = 60;
  TstUs max_gap_us_ = 50'000;
  TstUs max_scan_us_ = 150'000;

  bool open_ = false;
  Scan current_;
  ScanInfo current_info_;
  bool have_prev_ = false;
  std::uint16_t prev_rel_ = 0;
  TstUs last_block_tst_us_ = 0;  // first firing of the last block pushed

  std::array<Scan, kMaxReady> ready_;
  std::array<ScanInfo, kMaxReady> ready_info_;
  std::size_t ready_count_ = 0;
  std::uint64_t dropped_scans_ = 0;
};

}  // namespace armap::robosense
