// camera/captures.jsonl: one JSON object per capture, one line each.
//   {"capture_id":3,"tst_us":1778578212345678,"lens_mask":15,"files":["camera/3/lens0.jpg",...],
//    "status":"ok"}
// Unknown fields are ignored. A last line without its newline is a truncated tail, not an error.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "armap/core/capture_event.hpp"

namespace armap::bundle {

class CapturesLogError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::string format_capture_line(const CaptureEvent& event);  // with the trailing '\n'
// Throws CapturesLogError("LINE: what") for a malformed line.
CaptureEvent parse_capture_line(const std::string& line, std::size_t line_number);

struct CapturesLog {
  std::vector<CaptureEvent> captures;
  std::uint64_t truncated_tail_bytes = 0;
};

// A missing file means no captures (capture-bundle.md). Errors name the file and line.
CapturesLog read_captures_log(const std::string& path);

}  // namespace armap::bundle
