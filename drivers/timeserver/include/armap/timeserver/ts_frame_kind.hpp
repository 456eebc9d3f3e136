// Which frame of rig.md's table a CAN id is, for the ids the rig file assigns (time_server.ids).
#pragma once

#include <cstdint>
#include <optional>

#include "armap/config/rig_config.hpp"

namespace armap::timeserver {

using TsIds = config::TimeServerIds;

enum class TsFrameKind : std::uint8_t { kPps, kImuPulse, kCamFired, kStatus, kCamTrigger };
inline constexpr int kTsFrameKindCount = 5;

enum class CanDirection : std::uint8_t { kTsToHost, kHostToTs };

// rig.md's names: "TS_PPS", "TS_IMU_PULSE", "TS_CAM_FIRED", "TS_STATUS", "HOST_CAM_TRIGGER".
const char* frame_name(TsFrameKind kind);
// DLC from rig.md's table: 8 for the four time-server frames, 2 for HOST_CAM_TRIGGER.
std::uint8_t expected_dlc(TsFrameKind kind);
CanDirection frame_direction(TsFrameKind kind);
const char* to_string(CanDirection direction);  // "ts->host" | "host->ts"

// The kind of an 11-bit id (without SocketCAN flag bits), or nullopt when the rig assigns it none.
std::optional<TsFrameKind> frame_kind_of(std::uint32_t can_id, const TsIds& ids);
std::uint16_t can_id_of(TsFrameKind kind, const TsIds& ids);

}  // namespace armap::timeserver
