#include "armap/replay/recording_check.hpp"

#include <algorithm>
#include <exception>

#include "recording_checks.hpp"

namespace armap::replay {

bool RecordingCheck::ok() const {
  return std::all_of(streams.begin(), streams.end(), [](const StreamCheck& s) { return s.ok; });
}

std::string RecordingCheck::first_failure() const {
  for (const StreamCheck& s : streams) {
    if (!s.ok) return s.stream + ": " + (s.first_missing.empty() ? s.note : s.first_missing);
  }
  return {};
}

RecordingCheck check_recording(const RecordingCheckInput& input) {
  RecordingCheck out;
  // A stream whose recording cannot be read fails with the reason; the others are still checked.
  auto guarded = [&out](const std::string& stream, const std::string& unit, auto&& check) {
    try {
      check();
    } catch (const std::exception& e) {
      StreamCheck s;
      s.stream = stream;
      s.unit = unit;
      s.ok = false;
      s.note = e.what();
      out.streams.push_back(s);
    }
  };
  guarded("lidar", "datagrams", [&] {
    for (StreamCheck& s : detail::check_lidar_recording(input)) out.streams.push_back(std::move(s));
  });
  guarded("imu", "bytes", [&] { out.streams.push_back(detail::check_imu_recording(input)); });
  guarded("can", "frames", [&] { out.streams.push_back(detail::check_can_recording(input)); });
  return out;
}

}  // namespace armap::replay
