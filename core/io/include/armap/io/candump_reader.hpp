// Reader of candump -l logs with the bundle tail contract (dropped_tail.hpp). The tail, dropped and
// described by tail(), is everything from the first line that is no frame when no valid frame
// line follows it anywhere: a last line without its '\n' (cut off mid-write), the zeros a power
// loss leaves, garbage. A malformed line with valid frames after it is damage in the middle: an
// IoError "can.log:LINE: reason (line N is a valid frame again, ...)".
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "armap/io/candump_line.hpp"
#include "armap/io/dropped_tail.hpp"

namespace armap::io {

namespace detail {
class BufferedReader;
}

class CandumpReader {
 public:
  explicit CandumpReader(const std::string& path);
  ~CandumpReader();
  CandumpReader(CandumpReader&&) noexcept;
  CandumpReader& operator=(CandumpReader&&) noexcept;

  // False at the end. No allocation per line after warm-up (SocketCAN interface names fit the
  // std::string small-buffer, IFNAMSIZ = 16).
  bool next(CanLogRecord& out);

  std::uint64_t records() const { return records_; }
  std::uint64_t truncated_tail_bytes() const { return tail_.bytes; }
  // What was dropped after the last complete line (empty until next() returned false).
  const DroppedTail& tail() const { return tail_; }
  std::uint64_t lines() const { return line_; }
  const std::string& path() const { return path_; }

 private:
  bool end_with_tail(std::uint64_t offset);

  std::string path_;
  std::unique_ptr<detail::BufferedReader> in_;
  std::string why_;
  std::uint64_t line_ = 0;
  std::uint64_t records_ = 0;
  DroppedTail tail_;
  bool done_ = false;
};

}  // namespace armap::io
