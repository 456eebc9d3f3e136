#include "armap/types/capture_event.hpp"

namespace armap {

const char* to_string(CaptureStatus status) {
  switch (status) {
    case CaptureStatus::kOk:
      return "ok";
    case CaptureStatus::kLensFailed:
      return "lens_failed";
    case CaptureStatus::kTimeout:
      return "timeout";
    case CaptureStatus::kNoImages:
      return "no_images";
    case CaptureStatus::kUnknown:
      return "unknown";
  }
  return "unknown";
}

bool parse_capture_status(const std::string& text, CaptureStatus& out) {
  for (auto s : {CaptureStatus::kOk, CaptureStatus::kLensFailed, CaptureStatus::kTimeout, CaptureStatus::kNoImages}) {
    if (text == to_string(s)) {
      out = s;
      return true;
    }
  }
  return false;
}

}  // namespace armap
