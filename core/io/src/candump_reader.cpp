#include "armap/io/candump_reader.hpp"

#include "armap/io/file_handle.hpp"
#include "armap/io/io_error.hpp"
#include "buffered_reader.hpp"

namespace armap::io {

namespace {
// The longest line candump writes (a CAN FD frame with 64 bytes and a 15-character name) is under
// 200 bytes; anything much longer is not a candump log.
constexpr std::size_t kMaxLine = 1024;
}  // namespace

CandumpReader::CandumpReader(const std::string& path)
    : path_(path), in_(std::make_unique<detail::BufferedReader>(FileHandle(path, FileHandle::Mode::kRead))) {}

CandumpReader::~CandumpReader() = default;
CandumpReader::CandumpReader(CandumpReader&&) noexcept = default;
CandumpReader& CandumpReader::operator=(CandumpReader&&) noexcept = default;

bool CandumpReader::next(CanLogRecord& out) {
  if (done_) return false;
  std::string_view line;
  switch (in_->next_line(line, kMaxLine)) {
    case detail::LineStatus::kEnd:
      done_ = true;
      return false;
    case detail::LineStatus::kUnterminated:
      done_ = true;
      truncated_tail_bytes_ = line.size();
      return false;
    case detail::LineStatus::kTooLong:
      done_ = true;
      throw IoError::at_line(path_, line_ + 1,
                             "line longer than " + std::to_string(kMaxLine) + " bytes (not a candump log?)");
    case detail::LineStatus::kLine:
      break;
  }
  ++line_;
  if (!parse_candump_line(line, out, &why_)) {
    done_ = true;
    throw IoError::at_line(path_, line_, why_);
  }
  ++records_;
  return true;
}

}  // namespace armap::io
