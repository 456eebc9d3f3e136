// Fuzz target: core/io parse_candump_line on every line of the input and CandumpReader over the
// whole input as a file.
//
// Invariants checked besides "no crash, no sanitizer report, only IoError from the reader":
//   - a failed parse says why and leaves the record unchanged;
//   - whatever parses formats (format_candump_line does not refuse it) and parses back equal
//     (times floored to the microseconds the log keeps);
//   - the reader returns the same records as line-by-line parsing, up to the first line that is no
//     frame; it ends cleanly exactly when no frame line follows that one (the tail contract), and
//     its tail is then everything from that line (or the unterminated last line) to the end.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "armap/io/candump_line.hpp"
#include "armap/io/candump_reader.hpp"
#include "armap/io/io_error.hpp"
#include "fuzz_check.hpp"
#include "fuzz_memory_file.hpp"

namespace {

bool same(const armap::io::CanLogRecord& a, const armap::io::CanLogRecord& b) {
  return a.host_ns == b.host_ns && a.interface == b.interface && a.can_id == b.can_id && a.extended == b.extended &&
         a.rtr == b.rtr && a.dlc == b.dlc && a.data == b.data && a.error_frame == b.error_frame;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace armap::io;
  const std::string_view text(reinterpret_cast<const char*>(data), size);

  // Line by line, as the reader should see it: only '\n'-terminated lines of at most 1024 bytes
  // (the reader's limit) that parse are frames.
  constexpr std::size_t kMaxLine = 1024;
  std::vector<CanLogRecord> parsed;
  bool parse_failed = false, frame_after_failure = false;
  std::size_t start = 0, tail_start = 0;
  std::string why;
  while (start < text.size()) {
    const std::size_t nl = text.find('\n', start);
    if (nl == std::string_view::npos) break;
    const std::string_view line = text.substr(start, nl - start);
    const std::size_t line_start = start;
    start = nl + 1;
    CanLogRecord rec;
    rec.interface = "sentinel";
    why.clear();
    const bool ok = line.size() <= kMaxLine && parse_candump_line(line, rec, &why);
    if (parse_failed) {
      frame_after_failure = frame_after_failure || ok;
      continue;
    }
    if (!ok) {
      if (line.size() <= kMaxLine) {
        FUZZ_CHECK(!why.empty());
        FUZZ_CHECK(rec.interface == "sentinel" && rec.host_ns == 0 && rec.can_id == 0);
      }
      parse_failed = true;
      tail_start = line_start;
      continue;
    }
    const std::string formatted = format_candump_line(rec);  // throws (= finding) if it refuses
    CanLogRecord back;
    FUZZ_CHECK(parse_candump_line(formatted, back, &why));
    // The parser takes up to 9 fraction digits; the writer keeps microseconds (floored), as
    // candump does.
    FUZZ_CHECK(rec.host_ns >= 0);
    CanLogRecord floored = rec;
    floored.host_ns -= rec.host_ns % 1000;
    FUZZ_CHECK(same(floored, back));
    parsed.push_back(rec);
  }
  if (!parse_failed) tail_start = start;

  armap::fuzz::MemoryFile file(data, size);
  std::size_t read = 0;
  try {
    CandumpReader reader(file.path());
    CanLogRecord rec;
    while (reader.next(rec)) {
      FUZZ_CHECK(read < parsed.size());
      FUZZ_CHECK(same(rec, parsed[read]));
      ++read;
    }
    FUZZ_CHECK(reader.records() == read);
    FUZZ_CHECK(!frame_after_failure);
    FUZZ_CHECK(read == parsed.size());
    FUZZ_CHECK(reader.truncated_tail_bytes() == size - tail_start);
    FUZZ_CHECK(reader.tail().offset == tail_start || reader.tail().empty());
    FUZZ_CHECK(reader.tail().zero_bytes <= reader.tail().bytes);
  } catch (const IoError&) {
    // Only damage in the middle is an error: a line that is no frame with a frame after it.
    FUZZ_CHECK(parse_failed && frame_after_failure);
    FUZZ_CHECK(read == parsed.size());
  }
  return 0;
}
