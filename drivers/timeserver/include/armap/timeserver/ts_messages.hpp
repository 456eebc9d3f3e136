// The five frames of the time-server bus as typed values (rig.md "Time server on CAN").
//
// These are what the codec turns CAN frames into and back; they carry the board's own units
// (TST µs, µs since the last PPS edge, pulse sequence numbers). Turning "µs since the last PPS
// edge" into TST needs the PPS history and lives in pps_offset_tst.hpp.
#pragma once

#include <cstdint>
#include <variant>

#include "armap/types/time.hpp"

namespace armap::timeserver {

inline constexpr std::uint32_t kMaxUsSincePps = 999'999;  // rig.md: "in [0, 999999]"

// TS_PPS: the TST of this PPS edge (a whole second when GNSS-disciplined, free-running otherwise).
struct PpsEvent {
  TstUs tst_us = 0;
  friend bool operator==(const PpsEvent&, const PpsEvent&) = default;
};

// TS_IMU_PULSE: one edge of the 100 Hz pulse train on the IMU's SYNC_IN (pulse n of a second at
// n * 10000 µs). The sequence number grows by one per pulse and wraps at 2^32.
struct ImuPulseEvent {
  std::uint32_t sequence = 0;
  std::uint32_t us_since_pps = 0;
  friend bool operator==(const ImuPulseEvent&, const ImuPulseEvent&) = default;
};

// TS_CAM_FIRED: the shutter line went for capture `capture_id`; bit k of `lens_mask` = lens k fired.
struct CamFiredEvent {
  std::uint8_t capture_id = 0;
  std::uint8_t lens_mask = 0;
  std::uint32_t us_since_pps = 0;
  friend bool operator==(const CamFiredEvent&, const CamFiredEvent&) = default;
};

// TS_STATUS flag bits (rig.md). Bits 4..7 are not defined; they are kept in `flags` as sent.
inline constexpr std::uint8_t kStatusGnssLocked = 0x01;
inline constexpr std::uint8_t kStatusHoldover = 0x02;
inline constexpr std::uint8_t kStatusLidarPpsOut = 0x04;
inline constexpr std::uint8_t kStatusCameraReady = 0x08;

struct StatusEvent {
  std::uint8_t flags = 0;
  std::uint8_t satellites = 0;
  std::uint32_t uptime_s = 0;
  bool gnss_locked() const { return (flags & kStatusGnssLocked) != 0; }
  bool holdover() const { return (flags & kStatusHoldover) != 0; }
  bool lidar_pps_out() const { return (flags & kStatusLidarPpsOut) != 0; }
  bool camera_ready() const { return (flags & kStatusCameraReady) != 0; }
  friend bool operator==(const StatusEvent&, const StatusEvent&) = default;
};

// HOST_CAM_TRIGGER (host -> time server): fire the lenses in `lens_mask` for capture `capture_id`.
struct CamTriggerCommand {
  std::uint8_t capture_id = 0;
  std::uint8_t lens_mask = 0;
  friend bool operator==(const CamTriggerCommand&, const CamTriggerCommand&) = default;
};

// One decoded frame. A variant, so decoding never allocates.
using TsMessage = std::variant<PpsEvent, ImuPulseEvent, CamFiredEvent, StatusEvent, CamTriggerCommand>;

}  // namespace armap::timeserver
