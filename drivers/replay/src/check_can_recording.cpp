// CAN: every ts->host frame sent against the ts->host frames of the recording's can.log.
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "armap/bundle/bundle_layout.hpp"
#include "armap/io/candump_reader.hpp"
#include "armap/timeserver/can_log_frames.hpp"
#include "armap/timeserver/ts_frame_kind.hpp"
#include "in_order_match.hpp"
#include "recording_checks.hpp"

namespace armap::replay::detail {

namespace {

namespace fs = std::filesystem;

// A frame as the check compares it: id with its flags, DLC, the DLC data bytes.
struct Frame {
  struct can_frame frame {};
  friend bool operator==(const Frame& a, const Frame& b) {
    return a.frame.can_id == b.frame.can_id && a.frame.len == b.frame.len &&
           std::memcmp(a.frame.data, b.frame.data, std::min<std::size_t>(a.frame.len, 8)) == 0;
  }
};

}  // namespace

std::string describe_can_frame(const struct can_frame& frame, const config::TimeServerIds& ids) {
  const std::uint32_t id = frame.can_id & ((frame.can_id & CAN_EFF_FLAG) != 0 ? CAN_EFF_MASK : CAN_SFF_MASK);
  const auto kind = timeserver::frame_kind_of(id, ids);
  char hex[64];
  int n = std::snprintf(hex, sizeof hex, "%03" PRIX32 "#", id);
  for (int i = 0; i < frame.len && i < 8; ++i) n += std::snprintf(hex + n, sizeof hex - static_cast<std::size_t>(n), "%02X", frame.data[i]);
  return std::string(kind ? timeserver::frame_name(*kind) : "frame") + " " + hex;
}

StreamCheck check_can_recording(const RecordingCheckInput& in) {
  StreamCheck c;
  c.stream = "can";
  c.unit = "frames";
  const std::vector<struct can_frame>& sent = in.sent->can_frames;
  c.sent = sent.size();
  const config::TimeServerIds& ids = in.target_rig->time_server.ids;
  const std::string path = (fs::path(in.record_dir) / bundle::kCanLog).string();
  io::CandumpReader reader(path);
  io::CanLogRecord rec;
  // The recording's ts->host frames; the daemon's own HOST_CAM_TRIGGERs are skipped.
  InOrderMatch<Frame> match([&](Frame& out) {
    timeserver::LoggedCanFrame got;
    while (reader.next(rec)) {
      if (!timeserver::from_can_log_record(rec, ids, got, nullptr)) continue;
      if (got.direction != timeserver::CanDirection::kTsToHost) continue;
      out.frame = got.frame;
      return true;
    }
    return false;
  });
  for (std::size_t k = 0; k < sent.size(); ++k) {
    if (match.find(Frame{sent[k]})) {
      ++c.found;
      continue;
    }
    ++c.missing;
    if (c.first_missing.empty()) {
      c.first_missing = "frame " + std::to_string(k + 1) + " of " + std::to_string(sent.size()) + " (" +
                        describe_can_frame(sent[k], ids) + ") is not in " + path;
    }
  }
  c.extra = match.finish();
  c.ok = c.missing == 0;
  return c;
}

}  // namespace armap::replay::detail
