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
  const std::uint64_t at = in_->offset();
  std::string_view line;
  std::string problem;
  switch (in_->next_line(line, kMaxLine)) {
    case detail::LineStatus::kEnd:
      done_ = true;
      return false;
    case detail::LineStatus::kUnterminated:
      return end_with_tail(at);  // nothing can follow the last bytes of the file
    case detail::LineStatus::kTooLong:
      problem = "line longer than " + std::to_string(kMaxLine) + " bytes (not a candump log?)";
      in_->skip_line();
      break;
    case detail::LineStatus::kLine:
      if (parse_candump_line(line, out, &why_)) {
        ++line_;
        ++records_;
        return true;
      }
      problem = why_;
      break;
  }
  // A line that is no frame: the dropped tail if no frame follows it, corruption otherwise.
  const std::uint64_t bad_line = line_ + 1;
  for (std::uint64_t later = bad_line + 1;; ++later) {
    const detail::LineStatus s = in_->next_line(line, kMaxLine);
    if (s == detail::LineStatus::kTooLong) {
      if (!in_->skip_line()) break;
      continue;
    }
    if (s != detail::LineStatus::kLine) break;
    CanLogRecord probe;
    if (parse_candump_line(line, probe, nullptr)) {
      done_ = true;
      throw IoError::at_line(path_, bad_line,
                             problem + " (line " + std::to_string(later) +
                                 " is a valid frame again, so this is damage in the middle, not a cut-off tail)");
    }
  }
  return end_with_tail(at);
}

bool CandumpReader::end_with_tail(std::uint64_t offset) {
  done_ = true;
  FileHandle& file = in_->file();
  tail_ = make_dropped_tail(file, offset, file.size());
  // Printable text on one line, cut short, is an incomplete line; anything else is garbage.
  const std::uint64_t text_bytes = tail_.bytes - tail_.zero_bytes;
  tail_.garbage = text_bytes > kMaxLine;
  if (!tail_.garbage && text_bytes > 0) {
    std::string text(static_cast<std::size_t>(text_bytes), '\0');
    file.seek(offset);
    text.resize(file.read(text.data(), text.size()));
    for (const char c : text) {
      const auto u = static_cast<unsigned char>(c);
      if ((u < 0x20 && c != '\t' && c != '\r') || u >= 0x7F) tail_.garbage = true;
    }
  }
  return false;
}

}  // namespace armap::io
