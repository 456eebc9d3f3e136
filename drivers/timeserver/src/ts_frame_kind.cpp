#include "armap/timeserver/ts_frame_kind.hpp"

namespace armap::timeserver {

const char* frame_name(TsFrameKind kind) {
  switch (kind) {
    case TsFrameKind::kPps:
      return "TS_PPS";
    case TsFrameKind::kImuPulse:
      return "TS_IMU_PULSE";
    case TsFrameKind::kCamFired:
      return "TS_CAM_FIRED";
    case TsFrameKind::kStatus:
      return "TS_STATUS";
    case TsFrameKind::kCamTrigger:
      return "HOST_CAM_TRIGGER";
  }
  return "?";
}

std::uint8_t expected_dlc(TsFrameKind kind) { return kind == TsFrameKind::kCamTrigger ? 2 : 8; }

CanDirection frame_direction(TsFrameKind kind) {
  return kind == TsFrameKind::kCamTrigger ? CanDirection::kHostToTs : CanDirection::kTsToHost;
}

const char* to_string(CanDirection direction) { return direction == CanDirection::kHostToTs ? "host->ts" : "ts->host"; }

std::optional<TsFrameKind> frame_kind_of(std::uint32_t can_id, const TsIds& ids) {
  if (can_id == ids.pps) return TsFrameKind::kPps;
  if (can_id == ids.imu_pulse) return TsFrameKind::kImuPulse;
  if (can_id == ids.cam_fired) return TsFrameKind::kCamFired;
  if (can_id == ids.status) return TsFrameKind::kStatus;
  if (can_id == ids.cam_trigger) return TsFrameKind::kCamTrigger;
  return std::nullopt;
}

std::uint16_t can_id_of(TsFrameKind kind, const TsIds& ids) {
  switch (kind) {
    case TsFrameKind::kPps:
      return ids.pps;
    case TsFrameKind::kImuPulse:
      return ids.imu_pulse;
    case TsFrameKind::kCamFired:
      return ids.cam_fired;
    case TsFrameKind::kStatus:
      return ids.status;
    case TsFrameKind::kCamTrigger:
      return ids.cam_trigger;
  }
  return 0;
}

}  // namespace armap::timeserver
