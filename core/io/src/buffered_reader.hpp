// Internal: a read buffer over a FileHandle with exact byte accounting.
//
// The readers need to know precisely how many bytes they consumed (for error offsets and the
// truncated-tail count) and need lines without a length limit set by someone else's buffer. stdio's
// own buffering would hide both; this class keeps them explicit. Views returned by next_line() stay
// valid until the next call on the reader.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "armap/io/file_handle.hpp"

namespace armap::io::detail {

enum class LineStatus {
  kLine,          // a line ended by '\n' (the '\n' is consumed, not returned)
  kUnterminated,  // the last bytes of the file, with no '\n' after them
  kEnd,           // nothing left
  kTooLong,       // more than max_len bytes without a '\n'; nothing consumed
};

class BufferedReader {
 public:
  // Owns the file so that moving a reader never leaves a dangling pointer to it.
  explicit BufferedReader(FileHandle file, std::size_t capacity = std::size_t{1} << 16);
  FileHandle& file() { return file_; }
  const FileHandle& file() const { return file_; }

  // Reads n bytes, fewer only at the end of the file.
  std::size_t read(void* dst, std::size_t n) {
    if (end_ - pos_ >= n) {
      copy_out(dst, n);
      return n;
    }
    return read_slow(dst, n);
  }
  // Discards up to n bytes; returns how many there were.
  std::uint64_t skip(std::uint64_t n);
  LineStatus next_line(std::string_view& line, std::size_t max_len);
  // Discards everything up to and including the next '\n', however far; false if none came.
  bool skip_line();
  // Bytes consumed since the start of the file.
  std::uint64_t offset() const { return base_ + pos_; }
  void seek(std::uint64_t offset);

 private:
  void copy_out(void* dst, std::size_t n);
  std::size_t read_slow(void* dst, std::size_t n);
  // Moves the unread bytes to the front and reads more; false when the file has no more.
  bool fill();

  FileHandle file_;
  std::vector<std::uint8_t> buf_;
  std::size_t pos_ = 0;
  std::size_t end_ = 0;
  std::uint64_t base_ = 0;  // file offset of buf_[0]
};

}  // namespace armap::io::detail
