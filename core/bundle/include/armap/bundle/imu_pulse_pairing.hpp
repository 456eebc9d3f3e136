// Which time-server pulse made the IMU send each MTData2 message.
//
// imu.xbus has no timestamps of its own: its bytes are what the serial port gave. With SYNC_IN in
// SendLatest mode every message answers one TS_IMU_PULSE (rig.md "IMU behaviour"), and the
// recorder starts imu.xbus with the answer to the first pulse it logged in can.log. So the
// message with PacketCounter pc answers pulse
//     seq = s0 + (pc - pc0)            (both unwrapped)
// where s0 is the first pulse sequence number in can.log and pc0 the PacketCounter of the first
// message in imu.xbus (a corrupt first message still counts: the first good message's counter
// minus the MTData2 headers, FA FF 36, in the bytes before it). Lost pulse frames are bridged by interpolating between
// the neighbouring pulses' host times; the pulse numbers carry the timeline through the gap.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>

#include "armap/types/time.hpp"
#include "armap/io/candump_reader.hpp"
#include "armap/io/candump_writer.hpp"

namespace armap::bundle {

// Unwraps a counter of `bits` bits into a monotonically increasing 64-bit value.
class CounterUnwrapper {
 public:
  explicit CounterUnwrapper(int bits) : modulus_(std::uint64_t{1} << bits) {}
  std::uint64_t unwrap(std::uint64_t raw);

 private:
  std::uint64_t modulus_;
  bool have_ = false;
  std::uint64_t last_ = 0;
};

struct PulseTime {
  std::uint64_t seq = 0;  // unwrapped pulse sequence number
  HostNs host_ns = 0;
  bool logged = false;  // false: interpolated across lost frames
};

// Reads TS_IMU_PULSE frames from can.log ahead of everything else and answers "when was pulse
// seq received" for increasing seq.
class PulseTimeline {
 public:
  PulseTimeline(const std::string& can_log_path, std::uint16_t pulse_can_id, int pulse_hz);
  // First pulse sequence number in the log, if there is any pulse.
  std::optional<std::uint64_t> first_seq();
  // Host time of pulse `seq` (which must not decrease between calls). nullopt past the log's end.
  std::optional<PulseTime> time_of(std::uint64_t seq);

 private:
  bool read_next_pulse();

  std::unique_ptr<io::CandumpReader> reader_;
  std::uint16_t pulse_id_;
  HostNs nominal_period_ns_;
  CounterUnwrapper seq_unwrap_{32};
  std::deque<PulseTime> window_;  // logged pulses around the one asked for
  bool ended_ = false;
};

}  // namespace armap::bundle
