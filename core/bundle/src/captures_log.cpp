#include "armap/bundle/captures_log.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

namespace armap::bundle {

std::string format_capture_line(const CaptureEvent& e) {
  nlohmann::json j;
  j["capture_id"] = e.capture_id;
  j["tst_us"] = e.tst_us;
  j["lens_mask"] = e.lens_mask;
  j["files"] = e.files;
  j["status"] = to_string(e.status);
  return j.dump() + "\n";
}

CaptureEvent parse_capture_line(const std::string& line, std::size_t line_number, std::string* warning) {
  const std::string where = std::to_string(line_number) + ": ";
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(line);
  } catch (const nlohmann::json::parse_error& e) {
    throw CapturesLogError(where + "not valid JSON: " + e.what());
  }
  if (!j.is_object()) throw CapturesLogError(where + "expected a JSON object");
  auto need_uint = [&](const char* key, std::uint64_t max) -> std::uint64_t {
    if (!j.contains(key) || !j[key].is_number_unsigned()) {
      throw CapturesLogError(where + key + ": expected a non-negative integer");
    }
    const auto v = j[key].get<std::uint64_t>();
    if (v > max) throw CapturesLogError(where + key + ": value " + std::to_string(v) + " out of range");
    return v;
  };
  CaptureEvent e;
  e.capture_id = static_cast<std::uint32_t>(need_uint("capture_id", 0xFFFFFFFFu));
  e.tst_us = static_cast<TstUs>(need_uint("tst_us", static_cast<std::uint64_t>(INT64_MAX)));
  e.lens_mask = static_cast<std::uint8_t>(need_uint("lens_mask", 0xFF));
  if (!j.contains("files") || !j["files"].is_array())
    throw CapturesLogError(where + "files: expected an array of strings");
  for (const auto& f : j["files"]) {
    if (!f.is_string()) throw CapturesLogError(where + "files: expected an array of strings");
    e.files.push_back(f.get<std::string>());
  }
  if (!j.contains("status") || !j["status"].is_string()) {
    throw CapturesLogError(where + "status: expected a string (ok, lens_failed, timeout or no_images)");
  }
  const std::string status = j["status"].get<std::string>();
  if (!parse_capture_status(status, e.status)) {
    e.status = CaptureStatus::kUnknown;
    if (warning != nullptr) {
      const nlohmann::json shown = status;
      *warning = where + "capture " + std::to_string(e.capture_id) + ": status " +
                 shown.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) +
                 " is none of ok, lens_failed, timeout, no_images: read as a capture without usable images";
    }
  }
  return e;
}

bool has_usable_images(const CaptureEvent& event) {
  return event.status == CaptureStatus::kOk || event.status == CaptureStatus::kLensFailed;
}

namespace {

// Printable text on one line, cut short, is an incomplete line; anything else is garbage.
bool is_garbage(std::string_view bytes) {
  for (const char c : bytes) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 && c != '\t' && c != '\r') return true;
  }
  return false;
}

io::DroppedTail tail_from(const std::string& text, std::size_t offset) {
  io::DroppedTail t;
  t.offset = offset;
  t.bytes = text.size() - offset;
  std::size_t end = text.size();
  while (end > offset && text[end - 1] == '\0') --end;
  t.zero_bytes = text.size() - end;
  t.garbage = is_garbage(std::string_view(text).substr(offset, end - offset));
  return t;
}

}  // namespace

CapturesLog read_captures_log(const std::string& path, bool stop_at_damage) {
  CapturesLog log;
  if (!std::filesystem::exists(path)) return log;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CapturesLogError(path + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::size_t pos = 0, line_number = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    ++line_number;
    if (nl == std::string::npos) {
      log.tail = tail_from(text, pos);
      break;
    }
    const std::string line = text.substr(pos, nl - pos);
    const std::size_t line_start = pos;
    pos = nl + 1;
    if (line.empty()) continue;
    std::string warning;
    try {
      log.captures.push_back(parse_capture_line(line, line_number, &warning));
      if (!warning.empty()) log.warnings.push_back(path + ":" + warning);
      continue;
    } catch (const CapturesLogError& e) {
      // The tail if no capture line follows; damage in the middle otherwise.
      std::size_t later_pos = pos, later = line_number;
      for (std::size_t later_nl; (later_nl = text.find('\n', later_pos)) != std::string::npos; later_pos = later_nl + 1) {
        ++later;
        try {
          parse_capture_line(text.substr(later_pos, later_nl - later_pos), later);
        } catch (const CapturesLogError&) {
          continue;
        }
        const std::string message = path + ":" + e.what() + " (line " + std::to_string(later) +
                                    " is a valid capture again, so this is damage in the middle, not a cut-off tail)";
        if (!stop_at_damage) throw CapturesLogError(message);
        log.damage = message;
        return log;
      }
      log.tail = tail_from(text, line_start);
      break;
    }
  }
  log.truncated_tail_bytes = log.tail.bytes;
  return log;
}

}  // namespace armap::bundle
