// One press of the touch pad's "capture" button: four lens images sharing one TST.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "armap/types/time.hpp"

namespace armap {

// The statuses of capture-bundle.md; kUnknown is what a reader makes of any other (a capture
// without usable images), never written.
enum class CaptureStatus : std::uint8_t { kOk, kLensFailed, kTimeout, kNoImages, kUnknown };

const char* to_string(CaptureStatus status);
// Returns false (and leaves `out` alone) when `text` names none of the spec's statuses.
bool parse_capture_status(const std::string& text, CaptureStatus& out);

struct CaptureEvent {
  std::uint32_t capture_id = 0;    // wraps to the u8 of the CAN frames on the wire
  TstUs tst_us = 0;                // shutter time from TS_CAM_FIRED
  std::uint8_t lens_mask = 0;      // bit k = lens k fired
  std::vector<std::string> files;  // bundle-relative image paths, lens order
  CaptureStatus status = CaptureStatus::kOk;
};

}  // namespace armap
