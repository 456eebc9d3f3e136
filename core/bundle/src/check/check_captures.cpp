// camera/captures.jsonl: unique capture ids, images that exist, and a shutter time that the time
// server's TS_CAM_FIRED frame confirms.
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <set>

#include "armap/bundle/bundle_layout.hpp"
#include "armap/bundle/captures_log.hpp"
#include "check_context.hpp"

namespace armap::bundle::check {

void check_captures(CheckContext& ctx) {
  namespace fs = std::filesystem;
  CapturesLog log;
  try {
    log = read_captures_log(ctx.path(kCapturesJsonl));
  } catch (const std::exception& e) {
    ctx.report.error("captures-parse", e.what());
    return;
  }
  StreamCount& count = ctx.streams[kCapturesJsonl];
  count.records = log.captures.size();
  count.truncated_tail_bytes = log.truncated_tail_bytes;
  std::set<std::uint32_t> seen;
  std::uint64_t images = 0;
  for (const CaptureEvent& c : log.captures) {
    const std::string who = "capture " + std::to_string(c.capture_id);
    if (!seen.insert(c.capture_id).second) ctx.report.error("capture-id", who + ": id used twice");
    for (const std::string& f : c.files) {
      ++images;
      if (!fs::exists(fs::path(ctx.dir) / f)) ctx.report.error("capture-file", who + ": image " + f + " is missing");
    }
    bool confirmed = false;
    for (const auto& [id, tst] : ctx.cam_fired) {
      if (id == static_cast<std::uint8_t>(c.capture_id & 0xFF) && std::llabs(tst - c.tst_us) <= 1) confirmed = true;
    }
    if (!confirmed) {
      ctx.report.error("capture-time",
                       who + ": no TS_CAM_FIRED frame in can.log confirms its TST " + format_iso8601(c.tst_us));
    }
  }
  ctx.report.figure("captures", fmt_count(log.captures.size()) + " (" + fmt_count(images) + " images)");
}

}  // namespace armap::bundle::check
