// camera/captures.jsonl: unique capture ids, images that are JPEG or PNG files inside the bundle,
// statuses the spec lists, and a shutter time that the time server's TS_CAM_FIRED frame confirms.
#include <algorithm>
#include <array>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <set>

#include "armap/bundle/bundle_layout.hpp"
#include "armap/bundle/captures_log.hpp"
#include "check_context.hpp"

namespace armap::bundle::check {
namespace {

namespace fs = std::filesystem;

// Why `relative` is no image inside the bundle at `dir`, or empty. The spec names JPEG (or PNG).
std::string image_problem(const fs::path& dir, const std::string& relative) {
  const fs::path rel(relative);
  if (rel.empty() || rel.is_absolute()) return "is not a path relative to the bundle";
  for (const auto& part : rel) {
    if (part == "..") return "leaves the bundle ('..')";
  }
  std::error_code ec;
  const fs::path full = dir / rel;
  const fs::file_status st = fs::symlink_status(full, ec);
  if (st.type() == fs::file_type::not_found) return "is missing";
  // A link could point anywhere; the bundle must hold the image itself.
  if (st.type() == fs::file_type::symlink) return "is a symbolic link, not a file of the bundle";
  if (st.type() != fs::file_type::regular) return "is not a regular file";
  // A linked folder on the way (camera/ -> elsewhere) leaves the bundle too.
  const fs::path real = fs::canonical(full, ec), root = fs::canonical(dir, ec);
  const auto mismatch = std::mismatch(root.begin(), root.end(), real.begin(), real.end());
  if (ec || mismatch.first != root.end()) return "lies outside the bundle (through a linked folder)";
  std::array<unsigned char, 8> head{};
  std::ifstream in(full, std::ios::binary);
  in.read(reinterpret_cast<char*>(head.data()), head.size());
  if (!in && in.gcount() == 0) return "cannot be read";
  static constexpr std::array<unsigned char, 3> kJpeg{0xFF, 0xD8, 0xFF};
  static constexpr std::array<unsigned char, 8> kPng{0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  const auto got = static_cast<std::size_t>(in.gcount());
  if (got >= kJpeg.size() && std::memcmp(head.data(), kJpeg.data(), kJpeg.size()) == 0) return {};
  if (got >= kPng.size() && std::memcmp(head.data(), kPng.data(), kPng.size()) == 0) return {};
  return "is neither a JPEG nor a PNG image";
}

}  // namespace

void check_captures(CheckContext& ctx) {
  CapturesLog log;
  try {
    log = read_captures_log(ctx.path(kCapturesJsonl), true);
  } catch (const std::exception& e) {
    ctx.report.error("captures-parse", e.what());
    return;
  }
  StreamCount& count = ctx.streams[kCapturesJsonl];
  count.record_name = "line";
  count.records = log.captures.size();
  count.tail = log.tail;
  if (!log.damage.empty()) {
    ctx.report.error("captures-parse",
                     log.damage + " (" + fmt_count(log.captures.size()) + " captures read before it)");
  }
  for (const std::string& w : log.warnings) ctx.report.warning("capture-status", w);
  std::set<std::uint32_t> seen;
  std::uint64_t images = 0;
  for (const CaptureEvent& c : log.captures) {
    const std::string who = "capture " + std::to_string(c.capture_id);
    if (!seen.insert(c.capture_id).second) ctx.report.error("capture-id", who + ": id used twice");
    if (c.status == CaptureStatus::kNoImages && !c.files.empty()) {
      ctx.report.warning("capture-status", who + ": status no_images but " + fmt_count(c.files.size()) + " files listed");
    }
    for (const std::string& f : c.files) {
      ++images;
      const std::string problem = image_problem(ctx.dir, f);
      if (!problem.empty()) ctx.report.error("capture-file", who + ": image " + f + " " + problem);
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
