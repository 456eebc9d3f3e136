// Codec of the time-server frames (rig.md "Time server on CAN", payloads little-endian), both
// directions, on SocketCAN's `struct can_frame` so live sockets, the UNIX-socket stand-in and logs
// share it.
//
// Decoding is pure: no I/O, no allocation, no exceptions; a frame that is not exactly what rig.md's
// table says comes back with a reason and no message. Encoding writes the values it is given,
// unchecked (a test peer may need to send an out-of-range offset); the decoder is the judge.
#pragma once

#include <linux/can.h>

#include <string>

#include "armap/timeserver/ts_frame_error.hpp"
#include "armap/timeserver/ts_frame_kind.hpp"
#include "armap/timeserver/ts_messages.hpp"

namespace armap::timeserver {

struct TsDecodeResult {
  TsFrameError error = TsFrameError::kNone;
  TsMessage message;  // meaningful only when ok()
  bool ok() const { return error == TsFrameError::kNone; }
};

TsDecodeResult decode_ts_frame(const struct can_frame& frame, const TsIds& ids);

// One line for a log: what the frame is and why it was refused, e.g.
// "id 0x081 (TS_IMU_PULSE) DLC 7: wrong-dlc, expected DLC 8". Allocates; not for the hot path.
std::string describe_ts_frame_error(const struct can_frame& frame, TsFrameError error, const TsIds& ids);

struct can_frame encode_ts_frame(const PpsEvent& event, const TsIds& ids);
struct can_frame encode_ts_frame(const ImuPulseEvent& event, const TsIds& ids);
struct can_frame encode_ts_frame(const CamFiredEvent& event, const TsIds& ids);
struct can_frame encode_ts_frame(const StatusEvent& event, const TsIds& ids);
struct can_frame encode_ts_frame(const CamTriggerCommand& command, const TsIds& ids);
struct can_frame encode_ts_frame(const TsMessage& message, const TsIds& ids);

}  // namespace armap::timeserver
