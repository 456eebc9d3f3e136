// Which time-server pulse made the IMU send each MTData2 message, decided live.
//
// With SYNC_IN in SendLatest mode every pulse makes the MTi-3 send one message (rig.md "IMU
// behaviour"), and its PacketCounter grows by one per message sent. So once one message is known
// to answer pulse s0 with counter pc0, message pc answers pulse s0 + (pc - pc0) (both unwrapped):
// the same rule BundleReader's pairing applies to a recording (imu_pulse_pairing.hpp).
//
// The first pairing is by arrival: a message reaches the host one serial transfer after its pulse
// (~6 ms for 70 bytes at 115200 baud, under one 10 ms period), so it answers the newest pulse
// frame received before it. Every later message is checked against that: the pulse the counter
// rule names must have been received, and not more than `max_answer_delay_ns` before the
// message (a pulse whose frame was lost is placed a whole number of periods from the nearest
// received one). When it is not (the IMU missed a pulse, rebooted, or the pulse frames stopped), the
// pairing is made again by arrival and counted (`reanchors`). A single unanswered pulse is not
// told apart from a serial read delayed by a loaded host (both within max_answer_delay_ns); the
// MTi-3 answers every pulse unless it stalls or reboots, and those last longer.
//
// Host times are one clock for both inputs (the daemon uses CLOCK_REALTIME, the clock of the CAN
// frames' kernel stamps). Pure: no clock is read here.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>

#include "armap/types/time.hpp"

namespace armap::clock {

struct LivePulsePairingParams {
  // Longest time from a pulse frame's arrival to its answer's arrival. 3 periods at 100 Hz: a CAN
  // frame and a serial read each delayed by a loaded host still pair; a missed pulse does not.
  HostNs max_answer_delay_ns = 30'000'000;
  std::size_t keep_pulses = 64;  // pulses remembered (0.64 s at 100 Hz)
  // The pulse train's period (rig time_server.imu_pulse_hz). A pulse whose frame was lost on the
  // bus is placed this far from its neighbours, so the counter rule carries through the gap.
  HostNs pulse_period_ns = 10'000'000;
};

struct LivePulsePairingStats {
  std::uint64_t paired = 0;
  std::uint64_t unpaired = 0;   // no pulse received recently enough before the message
  std::uint64_t reanchors = 0;  // the counter rule disagreed with arrival: paired again by arrival
};

class LivePulsePairing {
 public:
  explicit LivePulsePairing(LivePulsePairingParams params = {}) : params_(params) {}

  // A TS_IMU_PULSE frame: its unwrapped sequence number and its host receive time.
  void on_pulse(std::uint64_t seq, HostNs host_ns);
  // The pulse the message with this PacketCounter, read at host_ns, answers; nullopt if none.
  std::optional<std::uint64_t> pair(std::uint16_t packet_counter, HostNs host_ns);

  const LivePulsePairingStats& stats() const { return stats_; }

 private:
  struct Pulse {
    std::uint64_t seq;
    HostNs host_ns;
  };
  // Host time pulse `seq` was, or would have been, received (lost frame: from the nearest one).
  std::optional<HostNs> arrival_of(std::uint64_t seq) const;
  const Pulse* newest_before(HostNs host_ns) const;

  LivePulsePairingParams params_;
  std::deque<Pulse> pulses_;  // increasing seq
  bool anchored_ = false;
  std::uint64_t anchor_seq_ = 0;
  std::uint64_t anchor_counter_ = 0;  // unwrapped
  bool have_counter_ = false;
  std::uint64_t counter_ = 0;  // unwrapped PacketCounter of the latest message
  LivePulsePairingStats stats_;
};

}  // namespace armap::clock
