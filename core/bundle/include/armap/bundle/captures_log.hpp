// camera/captures.jsonl: one JSON object per capture, one line each.
//   {"capture_id":3,"tst_us":1778578212345678,"lens_mask":15,"files":["camera/3/lens0.jpg",...],
//    "status":"ok"}
// Unknown fields are ignored. A status the spec does not list (ok, lens_failed, timeout,
// no_images) is read as CaptureStatus::kUnknown, a capture without usable images, with a warning;
// it never refuses the log (capture-bundle.md).
//
// Tail contract (armap/io/dropped_tail.hpp): from the first line that is no capture, when no valid
// capture line follows it, everything is the dropped tail: a last line cut off without its '\n',
// the zeros a power loss leaves, garbage. A malformed line with a valid one after it is damage in
// the middle: CapturesLogError "FILE:LINE: what (line N is a valid capture again, ...)".
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "armap/types/capture_event.hpp"
#include "armap/io/dropped_tail.hpp"

namespace armap::bundle {

class CapturesLogError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::string format_capture_line(const CaptureEvent& event);  // with the trailing '\n'
// Throws CapturesLogError("LINE: what") for a malformed line. An unknown status gives kUnknown and,
// if `warning` is given, a sentence saying so ("LINE: capture 3: status 'blurred' ...").
CaptureEvent parse_capture_line(const std::string& line, std::size_t line_number, std::string* warning = nullptr);

// True for the statuses whose `files` a consumer may use (ok; lens_failed for the lenses it has).
bool has_usable_images(const CaptureEvent& event);

struct CapturesLog {
  std::vector<CaptureEvent> captures;
  io::DroppedTail tail;                    // what followed the last complete capture line
  std::uint64_t truncated_tail_bytes = 0;  // tail.bytes
  std::vector<std::string> warnings;       // "FILE:LINE: ..." per capture with an unknown status
  std::string damage;                      // stop_at_damage: the error that ended the reading
};

// A missing file means no captures (capture-bundle.md). Errors name the file and line. With
// stop_at_damage, damage in the middle ends the reading instead of throwing: the captures before
// it are kept and `damage` holds the message (readers that need no capture warn and go on).
CapturesLog read_captures_log(const std::string& path, bool stop_at_damage = false);

}  // namespace armap::bundle
