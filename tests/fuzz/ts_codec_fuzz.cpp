// Fuzz target: drivers/timeserver, the CAN codec of the time-server frames and the can.log glue
// (what every frame of the CAN bus and every line of can.log goes through).
//
// Byte 0 even: the rest is binary frames of 13 bytes each (can_id u32 LE with SocketCAN's flag
// bits, DLC byte, 8 data bytes); the DLC is taken as sent, up to 255, as a hostile struct could
// carry it. Byte 0 odd: the rest is candump -l text, line by line through parse_candump_line and
// from_can_log_record. Invariants besides "no crash, no sanitizer report":
//   - a refused frame has a reason with a description; an accepted one re-encodes to the same
//     id, DLC and data bytes and decodes to the same message;
//   - a frame read from a log goes back into an equal log record.
#include <linux/can.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>

#include "armap/timeserver/can_log_frames.hpp"
#include "armap/timeserver/ts_codec.hpp"
#include "armap/io/candump_line.hpp"
#include "fuzz_check.hpp"

namespace {

using namespace armap::timeserver;

// rig.md's table: the rig file's defaults (0x080..0x083, 0x090).
const TsIds& rig_ids() {
  static const TsIds ids{};
  return ids;
}

void check_frame(const can_frame& frame) {
  const TsDecodeResult r = decode_ts_frame(frame, rig_ids());
  if (!r.ok()) {
    FUZZ_CHECK(!describe_ts_frame_error(frame, r.error, rig_ids()).empty());
    return;
  }
  const can_frame again = encode_ts_frame(r.message, rig_ids());
  FUZZ_CHECK(again.can_id == frame.can_id);
  FUZZ_CHECK(again.can_dlc == frame.can_dlc);
  FUZZ_CHECK(frame.can_dlc <= 8);
  FUZZ_CHECK(std::memcmp(again.data, frame.data, frame.can_dlc) == 0);
  const TsDecodeResult r2 = decode_ts_frame(again, rig_ids());
  FUZZ_CHECK(r2.ok() && r2.message == r.message);
}

void fuzz_binary(std::span<const std::uint8_t> bytes) {
  for (std::size_t at = 0; at + 13 <= bytes.size(); at += 13) {
    can_frame frame{};
    frame.can_id = std::uint32_t{bytes[at]} | std::uint32_t{bytes[at + 1]} << 8 | std::uint32_t{bytes[at + 2]} << 16 |
                   std::uint32_t{bytes[at + 3]} << 24;
    frame.can_dlc = bytes[at + 4];
    std::memcpy(frame.data, bytes.data() + at + 5, 8);
    check_frame(frame);
  }
}

void fuzz_log(std::string_view text) {
  std::string why;
  while (!text.empty()) {
    const std::size_t nl = text.find('\n');
    const std::string_view line = text.substr(0, nl);
    text = nl == std::string_view::npos ? std::string_view{} : text.substr(nl + 1);
    armap::io::CanLogRecord record;
    if (!armap::io::parse_candump_line(line, record, &why)) continue;
    LoggedCanFrame logged;
    if (!from_can_log_record(record, rig_ids(), logged, &why)) {
      FUZZ_CHECK(!why.empty());
      continue;
    }
    FUZZ_CHECK(logged.host_ns == record.host_ns);
    check_frame(logged.frame);
    const armap::io::CanLogRecord back = to_can_log_record(logged.frame, logged.host_ns, record.interface);
    FUZZ_CHECK(back.can_id == record.can_id && back.extended == record.extended && back.rtr == record.rtr &&
               back.dlc == record.dlc && back.data == record.data && back.error_frame == record.error_frame);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::span<const std::uint8_t> rest(data + 1, size - 1);
  if ((data[0] & 1) == 0) {
    fuzz_binary(rest);
  } else {
    fuzz_log(std::string_view(reinterpret_cast<const char*>(rest.data()), rest.size()));
  }
  return 0;
}
