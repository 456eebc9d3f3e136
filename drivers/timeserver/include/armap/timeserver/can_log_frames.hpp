// can.log glue for the recorder and the replayer: SocketCAN frames as candump -l records
// (core/io candump_line.hpp) and back, with the direction rig.md's table gives each id.
//
// candump -l keeps microseconds, so host_ns is floored to a whole µs on the way into a log; every
// other bit of the frame (id, the EFF/RTR/ERR flags, DLC, the DLC data bytes) round-trips exactly.
// Data bytes beyond the DLC are not logged and come back as zero.
#pragma once

#include <linux/can.h>

#include <string>

#include "armap/types/time.hpp"
#include "armap/timeserver/ts_frame_kind.hpp"
#include "armap/io/candump_line.hpp"

namespace armap::timeserver {

struct LoggedCanFrame {
  struct can_frame frame {};
  HostNs host_ns = 0;  // realtime ns, the log's clock
  CanDirection direction = CanDirection::kTsToHost;
};

// Throws std::invalid_argument for a frame no log line can hold (DLC > 8 on a classic frame).
io::CanLogRecord to_can_log_record(const struct can_frame& frame, HostNs host_ns, const std::string& interface);

// False (and `out` untouched) with a reason when the record is not a classic CAN frame
// (DLC > 8 cannot come from the reader, but records are plain structs anyone can fill).
bool from_can_log_record(const io::CanLogRecord& record, const TsIds& ids, LoggedCanFrame& out, std::string* why);

// HOST_CAM_TRIGGER's id is host -> ts; every other id (also ids the rig does not know) is what the
// host received.
CanDirection direction_of(const struct can_frame& frame, const TsIds& ids);

}  // namespace armap::timeserver
