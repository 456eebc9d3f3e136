// One RS-16's datagrams in, finished scans out: the decoder, the calibration it waits for, packet
// loss, clock state and scan assembly, wired the way the daemon and the tools use them.
//
// Vertical angles come from DIFOP. Until the first DIFOP arrives MSOP packets are rejected
// (kWaitingForDifop, counted), unless Rs16StreamOptions::allow_nominal_angles: then the rig's
// nominal angles are used, every such packet is counted (counters().nominal_angle_packets, and
// ScanInfo::nominal_angle_packets per scan) and using_nominal_angles() is true: a warning the
// caller must surface, because nominal angles are off by up to 0.03 deg per laser (sensors.md §1.4).
// The DIFOP's return mode and speed win over the rig's (they describe the packets actually sent);
// disagreement is flagged. Accepted MSOP packets pass an MsopReorderBuffer (msop_reorder.hpp) on
// their way to loss counting and assembly: a reordered pair is put back in counter order, a
// duplicate is dropped, a packet too late to be put back is dropped and stays counted as lost.
//
// No I/O, no threads; after warm-up on_msop() allocates nothing if the caller recycles scans
// through take_scan().
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include "armap/config/rig_config.hpp"
#include "armap/robosense/difop_packet.hpp"
#include "armap/robosense/lidar_clock_status.hpp"
#include "armap/robosense/msop_decoder.hpp"
#include "armap/robosense/msop_reorder.hpp"
#include "armap/robosense/scan_assembler.hpp"
#include "armap/robosense/sequence_tracker.hpp"

namespace armap::robosense {

struct Rs16StreamOptions {
  bool allow_nominal_angles = false;
  ClockPlausibility clock;
};

struct Rs16Counters {
  std::uint64_t msop_accepted = 0;
  std::array<std::uint64_t, kMsopStatusCount> msop_rejected{};  // by MsopStatus
  std::uint64_t lost_packets = 0;                               // from counter gaps (late ones included)
  std::uint64_t reordered_packets = 0;                          // put back in counter order
  std::uint64_t duplicate_packets = 0;                          // arrived twice; the copy dropped
  std::uint64_t late_packets = 0;                               // too late to put back: dropped, lost
  std::uint64_t sequence_resets = 0;
  std::uint64_t nominal_angle_packets = 0;
  std::uint64_t difop_accepted = 0;
  std::array<std::uint64_t, kDifopStatusCount> difop_rejected{};  // by DifopStatus
  std::uint64_t scans_complete = 0, scans_incomplete = 0;         // taken so far
  std::uint64_t points = 0;                                       // in scans taken so far

  std::uint64_t msop_rejected_total() const;
  std::uint64_t difop_rejected_total() const;
};

class Rs16Stream {
 public:
  Rs16Stream(const config::LidarConfig& lidar, std::uint8_t lidar_id, const Rs16StreamOptions& options = {});

  MsopCheck on_msop(std::span<const std::uint8_t> payload);
  DifopCheck on_difop(std::span<const std::uint8_t> payload);
  // End of input: the open scan is closed (and flagged unless it ended at the cut).
  void finish();

  std::size_t scans_ready() const { return assembler_.ready(); }
  bool take_scan(Scan& out, ScanInfo* info = nullptr);

  const Rs16Counters& counters() const { return counters_; }
  LidarClockStatus clock_status() const;
  AngleSource angle_source() const { return decoder_.calibration().source; }
  bool using_nominal_angles() const { return angle_source() == AngleSource::kNominal; }
  const Rs16Calibration& calibration() const { return decoder_.calibration(); }
  config::ReturnMode return_mode() const { return decoder_.config().return_mode; }
  bool return_mode_mismatch() const { return return_mode_mismatch_; }  // DIFOP vs rig
  bool port_mismatch() const { return port_mismatch_; }                // DIFOP's MSOP/DIFOP ports vs rig
  std::uint64_t dropped_scans() const { return assembler_.dropped_scans(); }
  const MsopDecoder& decoder() const { return decoder_; }

 private:
  Rs16Calibration nominal_calibration(double distance_lsb_m) const;
  // Loss counting and assembly of one packet in counter order.
  void assemble(const MsopPacket& packet);
  // Every packet the reorder buffer lets go now.
  void drain_reorder();

  config::LidarConfig lidar_;
  Rs16StreamOptions options_;
  MsopDecoder decoder_;
  MsopReorderBuffer reorder_;
  ScanAssembler assembler_;
  SequenceTracker sequence_;
  Rs16Counters counters_;
  std::optional<DifopInfo> last_difop_;
  DifopInfo scratch_difop_;
  int last_header_year_ = 0;
  bool return_mode_mismatch_ = false;
  bool port_mismatch_ = false;
};

}  // namespace armap::robosense
