// Our time-server board on CAN (rig.md "Time server on CAN"): PPS, 100 Hz IMU pulses phase-locked
// to PPS, status, and the camera trigger / fired exchange; a few frames are lost on the way.
#pragma once

#include <cstdint>
#include <vector>

#include "armap/core/time.hpp"
#include "armap/sim/random.hpp"
#include "armap/sim/wire_record.hpp"

namespace armap::sim {

struct CaptureRequest {
  std::uint8_t capture_id = 0;
  TstUs trigger_tst_us = 0;   // when the host's HOST_CAM_TRIGGER is on the bus
  std::uint8_t lens_mask = 0x0F;
};

struct TimeServerSimConfig {
  std::uint16_t id_pps = 0x080, id_imu_pulse = 0x081, id_cam_fired = 0x082, id_status = 0x083,
                id_cam_trigger = 0x090;
  int imu_pulse_hz = 100;
  std::uint32_t pulse_seq_at_start = 0;
  double frame_loss_probability = 0.001;  // per ts -> host frame
  double fire_delay_max_us = 5000.0;      // shutter fires within 5 ms of the trigger
  std::uint8_t satellites = 12;
  std::uint32_t uptime_at_start_s = 600;
};

struct TimeServerOutput {
  std::vector<CanWireFrame> frames;      // every frame on the bus, in bus order
  std::vector<TstUs> imu_pulse_tst_us;   // every pulse edge (the IMU sees all, CAN may lose some)
  std::vector<TstUs> cam_fired_tst_us;   // per capture request, in request order
};

// Frames for [tst_begin_us, tst_end_us); tst_begin_us need not be on a second.
TimeServerOutput simulate_time_server(const TimeServerSimConfig& config, TstUs tst_begin_us,
                                      TstUs tst_end_us, const std::vector<CaptureRequest>& captures,
                                      std::uint64_t seed);

}  // namespace armap::sim
