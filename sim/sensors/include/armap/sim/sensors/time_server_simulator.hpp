// Our time-server board on CAN (rig.md "Time server on CAN"): PPS, 100 Hz IMU pulses phase-locked
// to PPS, status, and the camera trigger / fired exchange; a few frames are lost on the way.
#pragma once

#include <cstdint>
#include <vector>

#include "armap/types/time.hpp"
#include "armap/sim/common/random.hpp"
#include "armap/sim/sensors/wire_record.hpp"

namespace armap::sim {

struct CaptureRequest {
  std::uint8_t capture_id = 0;
  TstUs trigger_tst_us = 0;  // when the host's HOST_CAM_TRIGGER is on the bus
  std::uint8_t lens_mask = 0x0F;
};

struct TimeServerSimConfig {
  std::uint16_t id_pps = 0x080, id_imu_pulse = 0x081, id_cam_fired = 0x082, id_status = 0x083, id_cam_trigger = 0x090;
  int imu_pulse_hz = 100;
  std::uint32_t pulse_seq_at_start = 0;
  double frame_loss_probability = 0.001;  // per ts -> host frame
  double fire_delay_min_us = 500.0;       // trigger frame received -> shutter line, uniform in
  double fire_delay_max_us = 5000.0;      // [min, max]: fires within 5 ms of the trigger
  std::uint8_t satellites = 12;
  std::uint32_t uptime_at_start_s = 600;
};

struct TimeServerOutput {
  std::vector<CanWireFrame> frames;     // every frame on the bus, in bus order
  std::vector<TstUs> imu_pulse_tst_us;  // every pulse edge (the IMU sees all, CAN may lose some)
  std::vector<TstUs> cam_fired_tst_us;  // per capture request, in request order
  std::uint64_t frames_lost = 0;        // frames with lost = true
};

// Frames due in [tst_begin_us, tst_end_us); tst_begin_us need not be on a second.
//
// Bus model: every frame becomes due at its instant (PPS edge, pulse edge, trigger, fire) and goes
// out when the bus is free; among frames waiting, the lowest id wins arbitration, so frames due
// at the same instant go out PPS, IMU pulse, status in that order. CanWireFrame::tst_us is the end
// of the frame (when a receiving controller has it); a frame takes can_frame_bits() * 2 us.
// PPS and TS_STATUS are due at each whole second, pulses at every 1e6 / imu_pulse_hz us of the
// PPS grid (pulse_seq_at_start is the sequence number of the first pulse in the window), uptime
// counts from uptime_at_start_s at tst_begin_us. The shutter fires fire_delay after the trigger
// frame was received and TS_CAM_FIRED is due at that instant; its offset counts from the whole
// second at or before the fire. Only requests whose trigger lies in the window produce frames (the
// others still get a cam_fired_tst_us entry, trigger + delay). Every random draw (loss per frame,
// fire delay per capture) comes from a stream keyed on the seed and the frame's id and due time, so
// the same frame gets the same fate whatever window it is simulated in.
TimeServerOutput simulate_time_server(const TimeServerSimConfig& config, TstUs tst_begin_us, TstUs tst_end_us,
                                      const std::vector<CaptureRequest>& captures, std::uint64_t seed);

}  // namespace armap::sim
