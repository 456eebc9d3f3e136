#include "armap/timeserver/can_log_frames.hpp"

#include <cstring>
#include <stdexcept>

namespace armap::timeserver {

io::CanLogRecord to_can_log_record(const struct can_frame& frame, HostNs host_ns, const std::string& interface) {
  if (frame.len > CAN_MAX_DLEN) {
    throw std::invalid_argument("CAN frame with DLC " + std::to_string(frame.len) + " (> 8) cannot be logged");
  }
  io::CanLogRecord r;
  r.host_ns = host_ns;
  r.interface = interface;
  r.error_frame = (frame.can_id & CAN_ERR_FLAG) != 0;
  r.extended = !r.error_frame && (frame.can_id & CAN_EFF_FLAG) != 0;
  r.rtr = !r.error_frame && (frame.can_id & CAN_RTR_FLAG) != 0;
  r.can_id = frame.can_id & (r.error_frame ? CAN_ERR_MASK : r.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  r.dlc = frame.len;
  // An RTR frame carries a DLC but no data bytes on the wire.
  if (!r.rtr) std::memcpy(r.data.data(), frame.data, frame.len);
  return r;
}

bool from_can_log_record(const io::CanLogRecord& record, const TsIds& ids, LoggedCanFrame& out, std::string* why) {
  if (record.dlc > CAN_MAX_DLEN) {
    if (why) *why = "DLC " + std::to_string(record.dlc) + " > 8: not a classic CAN frame";
    return false;
  }
  LoggedCanFrame f;
  f.frame.can_id = record.can_id;
  if (record.error_frame) {
    f.frame.can_id = (record.can_id & CAN_ERR_MASK) | CAN_ERR_FLAG;
  } else if (record.extended) {
    f.frame.can_id = (record.can_id & CAN_EFF_MASK) | CAN_EFF_FLAG;
  } else {
    f.frame.can_id = record.can_id & CAN_SFF_MASK;
  }
  if (record.rtr) f.frame.can_id |= CAN_RTR_FLAG;
  f.frame.len = record.dlc;
  if (!record.rtr) std::memcpy(f.frame.data, record.data.data(), record.dlc);
  f.host_ns = record.host_ns;
  f.direction = direction_of(f.frame, ids);
  out = f;
  return true;
}

CanDirection direction_of(const struct can_frame& frame, const TsIds& ids) {
  const bool standard_data = (frame.can_id & (CAN_EFF_FLAG | CAN_ERR_FLAG | CAN_RTR_FLAG)) == 0;
  return standard_data && (frame.can_id & CAN_SFF_MASK) == ids.cam_trigger ? CanDirection::kHostToTs
                                                                           : CanDirection::kTsToHost;
}

}  // namespace armap::timeserver
