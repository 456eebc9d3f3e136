#include "armap/timeserver/ts_codec.hpp"

#include <cstdio>
#include <limits>

#include "armap/io/byte_order.hpp"

namespace armap::timeserver {
namespace {

using io::load_le16;
using io::load_le32;
using io::load_le64;

TsDecodeResult fail(TsFrameError error) { return TsDecodeResult{error, TsMessage{}}; }

struct can_frame blank_frame(std::uint16_t id, std::uint8_t dlc) {
  struct can_frame f {};
  f.can_id = id;
  f.len = dlc;
  return f;
}

}  // namespace

TsDecodeResult decode_ts_frame(const struct can_frame& frame, const TsIds& ids) {
  // Flag order matters: an error frame also has arbitrary id bits, and an extended id with the
  // low bits of a rig id must not pass for it.
  if ((frame.can_id & CAN_ERR_FLAG) != 0) return fail(TsFrameError::kErrorFrame);
  if ((frame.can_id & CAN_EFF_FLAG) != 0) return fail(TsFrameError::kExtendedId);
  if ((frame.can_id & CAN_RTR_FLAG) != 0) return fail(TsFrameError::kRemoteFrame);
  // A standard frame with id bits above bit 10 cannot come off a classic bus; not a rig id either.
  const auto kind = frame_kind_of(frame.can_id, ids);
  if (!kind) return fail(TsFrameError::kUnknownId);
  if (frame.len != expected_dlc(*kind)) return fail(TsFrameError::kWrongDlc);
  const std::uint8_t* d = frame.data;
  switch (*kind) {
    case TsFrameKind::kPps: {
      const std::uint64_t tst = load_le64(d);
      if (tst > static_cast<std::uint64_t>(std::numeric_limits<TstUs>::max())) {
        return fail(TsFrameError::kTstOutOfRange);
      }
      return {TsFrameError::kNone, PpsEvent{static_cast<TstUs>(tst)}};
    }
    case TsFrameKind::kImuPulse: {
      const ImuPulseEvent e{load_le32(d), load_le32(d + 4)};
      if (e.us_since_pps > kMaxUsSincePps) return fail(TsFrameError::kOffsetOutOfRange);
      return {TsFrameError::kNone, e};
    }
    case TsFrameKind::kCamFired: {
      if (load_le16(d + 2) != 0) return fail(TsFrameError::kReservedNotZero);
      const CamFiredEvent e{d[0], d[1], load_le32(d + 4)};
      if (e.us_since_pps > kMaxUsSincePps) return fail(TsFrameError::kOffsetOutOfRange);
      return {TsFrameError::kNone, e};
    }
    case TsFrameKind::kStatus: {
      if (load_le16(d + 2) != 0) return fail(TsFrameError::kReservedNotZero);
      return {TsFrameError::kNone, StatusEvent{d[0], d[1], load_le32(d + 4)}};
    }
    case TsFrameKind::kCamTrigger:
      return {TsFrameError::kNone, CamTriggerCommand{d[0], d[1]}};
  }
  return fail(TsFrameError::kUnknownId);
}

std::string describe_ts_frame_error(const struct can_frame& frame, TsFrameError error, const TsIds& ids) {
  char head[96];
  const bool eff = (frame.can_id & CAN_EFF_FLAG) != 0;
  const std::uint32_t id = frame.can_id & (eff ? CAN_EFF_MASK : CAN_SFF_MASK);
  std::snprintf(head, sizeof head, eff ? "id 0x%08X" : "id 0x%03X", static_cast<unsigned>(id));
  std::string out = head;
  // A plain flag and value: g++ 12 sees a maybe-uninitialized optional through the switch below.
  bool known = false;
  TsFrameKind kind = TsFrameKind::kPps;
  if (const auto k = frame_kind_of(id, ids); k && !eff) {
    known = true;
    kind = *k;
    out += " (";
    out += frame_name(kind);
    out += ')';
  }
  out += " DLC " + std::to_string(frame.len) + ": " + to_string(error);
  switch (error) {
    case TsFrameError::kWrongDlc:
      if (known) out += ", expected DLC " + std::to_string(expected_dlc(kind));
      break;
    case TsFrameError::kOffsetOutOfRange:
      out += ", µs since PPS " + std::to_string(load_le32(frame.data + 4)) + " > 999999";
      break;
    case TsFrameError::kReservedNotZero:
      out += ", bytes 2..3 = " + std::to_string(load_le16(frame.data + 2)) + ", rig.md fixes them at 0";
      break;
    case TsFrameError::kUnknownId:
      out += ", the rig assigns this id no time-server frame";
      break;
    case TsFrameError::kExtendedId:
      out += ", the time-server bus uses 11-bit ids only";
      break;
    default:
      break;
  }
  return out;
}

struct can_frame encode_ts_frame(const PpsEvent& event, const TsIds& ids) {
  struct can_frame f = blank_frame(ids.pps, 8);
  io::store_le64(f.data, static_cast<std::uint64_t>(event.tst_us));
  return f;
}

struct can_frame encode_ts_frame(const ImuPulseEvent& event, const TsIds& ids) {
  struct can_frame f = blank_frame(ids.imu_pulse, 8);
  io::store_le32(f.data, event.sequence);
  io::store_le32(f.data + 4, event.us_since_pps);
  return f;
}

struct can_frame encode_ts_frame(const CamFiredEvent& event, const TsIds& ids) {
  struct can_frame f = blank_frame(ids.cam_fired, 8);
  f.data[0] = event.capture_id;
  f.data[1] = event.lens_mask;
  io::store_le32(f.data + 4, event.us_since_pps);
  return f;
}

struct can_frame encode_ts_frame(const StatusEvent& event, const TsIds& ids) {
  struct can_frame f = blank_frame(ids.status, 8);
  f.data[0] = event.flags;
  f.data[1] = event.satellites;
  io::store_le32(f.data + 4, event.uptime_s);
  return f;
}

struct can_frame encode_ts_frame(const CamTriggerCommand& command, const TsIds& ids) {
  struct can_frame f = blank_frame(ids.cam_trigger, 2);
  f.data[0] = command.capture_id;
  f.data[1] = command.lens_mask;
  return f;
}

struct can_frame encode_ts_frame(const TsMessage& message, const TsIds& ids) {
  return std::visit([&](const auto& m) { return encode_ts_frame(m, ids); }, message);
}

}  // namespace armap::timeserver
