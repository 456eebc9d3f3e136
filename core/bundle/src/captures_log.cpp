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

CaptureEvent parse_capture_line(const std::string& line, std::size_t line_number) {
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
  if (!j.contains("status") || !j["status"].is_string() ||
      !parse_capture_status(j["status"].get<std::string>(), e.status)) {
    throw CapturesLogError(where + "status: expected one of ok, lens_failed, timeout");
  }
  return e;
}

CapturesLog read_captures_log(const std::string& path) {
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
      log.truncated_tail_bytes = text.size() - pos;
      break;
    }
    const std::string line = text.substr(pos, nl - pos);
    pos = nl + 1;
    if (line.empty()) continue;
    try {
      log.captures.push_back(parse_capture_line(line, line_number));
    } catch (const CapturesLogError& e) {
      throw CapturesLogError(path + ":" + e.what());
    }
  }
  return log;
}

}  // namespace armap::bundle
