// Reader of candump -l logs with the bundle tail contract: a malformed line in the middle is an
// IoError "can.log:LINE: reason"; a last line without its '\n' is the truncated tail of a log cut
// off mid-write (power loss), dropped and counted, not an error.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "armap/io/candump_line.hpp"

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
  std::uint64_t truncated_tail_bytes() const { return truncated_tail_bytes_; }
  std::uint64_t lines() const { return line_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::unique_ptr<detail::BufferedReader> in_;
  std::string why_;
  std::uint64_t line_ = 0;
  std::uint64_t records_ = 0;
  std::uint64_t truncated_tail_bytes_ = 0;
  bool done_ = false;
};

}  // namespace armap::io
