#include "buffered_reader.hpp"

#include <algorithm>
#include <cstring>
#include <utility>

namespace armap::io::detail {

BufferedReader::BufferedReader(FileHandle file, std::size_t capacity) : file_(std::move(file)), buf_(capacity) {}

void BufferedReader::copy_out(void* dst, std::size_t n) {
  if (n != 0) std::memcpy(dst, buf_.data() + pos_, n);
  pos_ += n;
}

std::size_t BufferedReader::read_slow(void* dst, std::size_t n) {
  auto* out = static_cast<std::uint8_t*>(dst);
  std::size_t done = 0;
  while (done < n) {
    if (pos_ == end_) {
      // Large reads bypass the buffer instead of copying through it.
      if (n - done >= buf_.size()) {
        base_ += end_;
        pos_ = end_ = 0;
        const std::size_t got = file_.read(out + done, n - done);
        base_ += got;
        return done + got;
      }
      if (!fill()) break;
    }
    const std::size_t k = std::min(n - done, end_ - pos_);
    copy_out(out + done, k);
    done += k;
  }
  return done;
}

std::uint64_t BufferedReader::skip(std::uint64_t n) {
  std::uint64_t done = 0;
  while (done < n) {
    if (pos_ == end_ && !fill()) break;
    const std::uint64_t k = std::min<std::uint64_t>(n - done, end_ - pos_);
    pos_ += static_cast<std::size_t>(k);
    done += k;
  }
  return done;
}

bool BufferedReader::fill() {
  if (pos_ != 0) {
    std::memmove(buf_.data(), buf_.data() + pos_, end_ - pos_);
    base_ += pos_;
    end_ -= pos_;
    pos_ = 0;
  }
  if (end_ == buf_.size()) return false;
  const std::size_t got = file_.read(buf_.data() + end_, buf_.size() - end_);
  end_ += got;
  return got != 0;
}

LineStatus BufferedReader::next_line(std::string_view& line, std::size_t max_len) {
  // A line of max_len bytes plus its '\n' must fit in the buffer.
  max_len = std::min(max_len, buf_.size() - 1);
  std::size_t scanned = 0;
  for (;;) {
    const char* start = reinterpret_cast<const char*>(buf_.data() + pos_);
    const std::size_t avail = end_ - pos_;
    const void* nl = std::memchr(start + scanned, '\n', avail - scanned);
    if (nl != nullptr) {
      const auto len = static_cast<std::size_t>(static_cast<const char*>(nl) - start);
      if (len > max_len) return LineStatus::kTooLong;
      line = std::string_view(start, len);
      pos_ += len + 1;
      return LineStatus::kLine;
    }
    if (avail > max_len) return LineStatus::kTooLong;
    scanned = avail;
    if (!fill()) {
      if (end_ == pos_) return LineStatus::kEnd;
      line = std::string_view(reinterpret_cast<const char*>(buf_.data() + pos_), end_ - pos_);
      pos_ = end_;
      return LineStatus::kUnterminated;
    }
  }
}

bool BufferedReader::skip_line() {
  for (;;) {
    const void* nl = std::memchr(buf_.data() + pos_, '\n', end_ - pos_);
    if (nl != nullptr) {
      pos_ = static_cast<std::size_t>(static_cast<const std::uint8_t*>(nl) - buf_.data()) + 1;
      return true;
    }
    pos_ = end_;
    if (!fill()) return false;
  }
}

void BufferedReader::seek(std::uint64_t offset) {
  file_.seek(offset);
  base_ = offset;
  pos_ = end_ = 0;
}

}  // namespace armap::io::detail
