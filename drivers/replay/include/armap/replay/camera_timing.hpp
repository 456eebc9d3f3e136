// The two numbers the replayer's camera role computes for each HOST_CAM_TRIGGER the daemon sends.
//
// Capture ids: the daemon numbers its captures 1, 2, 3, ... (u32), but HOST_CAM_TRIGGER carries only
// the low byte (rig.md). The replayer needs the full id to name the folder the daemon's directory
// camera reads (camera/<id>/lens<k>.jpg). ASSUMPTION: the daemon's ids start at 1 and grow by one
// per capture, and fewer than 256 captures pass between two triggers the replayer sees, so the
// 8-bit value is unwrapped forward from 0 (bundle::CounterUnwrapper(8)): 1..255, then 0 -> 256,
// 1 -> 257. A repeated low byte (the same capture triggered again) keeps its id. A daemon that
// restarted its numbering mid-replay would be read as having wrapped.
//
// "µs since the last PPS" for TS_CAM_FIRED: the replay plays the recording's time at `speed`, so
// the time since the last TS_PPS in the recording's own clock is the wall time since that PPS was
// due times the speed. Clamped to rig.md's [0, 999999] (a PPS lost in the recording, or a trigger
// long after the bundle's last second, must still give a frame the daemon accepts).
#pragma once

#include <chrono>
#include <cstdint>

#include "armap/bundle/imu_pulse_pairing.hpp"

namespace armap::replay {

class CaptureIdUnwrapper {
 public:
  CaptureIdUnwrapper();
  std::uint32_t full_id(std::uint8_t low_byte);

 private:
  bundle::CounterUnwrapper unwrapper_;
};

std::uint32_t us_since_pps(std::chrono::nanoseconds wall_since_pps, double speed);

}  // namespace armap::replay
