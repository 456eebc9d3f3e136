// "µs since the last PPS edge" (TS_IMU_PULSE, TS_CAM_FIRED) turned into TST.
//
// An offset names an instant only together with its second. The second is not simply "the newest
// TS_PPS received":
//   - a TS_PPS can be lost (rig.md): the next second's events then count from a PPS the host never
//     saw;
//   - a frame due in the last few hundred µs of a second can lose arbitration and go out after the
//     next TS_PPS while its offset still counts from the old edge (docs/simulator.md "Known limits").
// Both are solved by asking which second, on the PPS grid of the newest known instant, puts the
// event nearest to where the host clock says it happened. The host clock only has to be right to
// well under half a second over the gap, which bus latency (ms) and host clock drift (< 100 ppm,
// i.e. < 0.1 s over 1000 s) leave it, while the TST itself comes exactly from the time server.
//
// The nearest known instant is kept fresh by the IMU pulses: pulse n of a second lies at
// n * 1e6 / imu_pulse_hz µs and the sequence grows by one per pulse (rig.md), so a pulse's TST
// follows from an earlier pulse's exactly, without the host clock, and carries the timeline
// through a lost second. The host clock is the fallback when the sequence breaks (board restart,
// a sequence jump that disagrees with the offsets).
//
// This is the small piece the camera capture needs; the full TST timeline (IMU sample stamps,
// clock models) belongs to core/clock.
#pragma once

#include <cstdint>
#include <optional>

#include "armap/types/time.hpp"
#include "armap/timeserver/ts_messages.hpp"

namespace armap::timeserver {

// An instant known in both clocks: its TST is second_tst_us + us_since_pps, where second_tst_us
// is the TST of the PPS edge that began its second; host_ns is when the host received the frame
// that told it (the same host clock as the events resolved against it).
struct PpsAnchor {
  TstUs second_tst_us = 0;
  std::uint32_t us_since_pps = 0;
  HostNs host_ns = 0;
  TstUs tst_us() const { return second_tst_us + us_since_pps; }
};

// TST of an event stamped `us_since_pps`, received at `event_host_ns`: the second on the anchor's
// PPS grid (second_tst_us + k * 1 s) that puts the event nearest to anchor.tst_us() + the host
// time elapsed since the anchor. Works for events before the anchor too (negative elapsed time).
TstUs tst_from_us_since_pps(const PpsAnchor& anchor, std::uint32_t us_since_pps, HostNs event_host_ns);

struct PpsOffsetStats {
  std::uint64_t pps_frames = 0;
  std::uint64_t pps_not_on_grid = 0;  // a PPS whose TST is not a whole number of seconds after the last
  std::uint64_t pulses = 0;
  std::uint64_t pulses_by_sequence = 0;   // dated from an earlier pulse's sequence number
  std::uint64_t pulses_by_host_time = 0;  // dated from the host clock (sequence broken or unknown)
  std::uint64_t pulses_undated = 0;       // before any PPS: no second to count from
  std::uint64_t sequence_breaks = 0;      // sequence step that disagrees with offsets or host time
  std::uint64_t seconds_bridged = 0;      // PPS edges seen only through pulses (lost TS_PPS)
};

// Fed with every decoded TS_PPS and TS_IMU_PULSE (in receive order) by the loop that reads the
// time-server transport; answers TST for any "µs since PPS" event. Pure: no I/O, no allocation.
class PpsOffsetResolver {
 public:
  explicit PpsOffsetResolver(int imu_pulse_hz = 100);

  void on_pps(const PpsEvent& pps, HostNs host_ns);
  // The pulse's TST, or nullopt before the first PPS.
  std::optional<TstUs> on_imu_pulse(const ImuPulseEvent& pulse, HostNs host_ns);
  // TST of an event (e.g. TS_CAM_FIRED) received at host_ns, or nullopt before the first PPS.
  std::optional<TstUs> resolve(std::uint32_t us_since_pps, HostNs host_ns) const;

  const PpsAnchor& anchor() const { return anchor_; }  // the newest known instant
  const PpsOffsetStats& stats() const { return stats_; }

 private:
  std::int64_t pulse_period_us_;
  bool have_anchor_ = false;
  PpsAnchor anchor_;
  bool have_pulse_ = false;
  std::uint32_t last_pulse_sequence_ = 0;
  TstUs last_pulse_tst_us_ = 0;
  TstUs last_pps_tst_us_ = 0;
  bool have_pps_ = false;
  PpsOffsetStats stats_;
};

}  // namespace armap::timeserver
