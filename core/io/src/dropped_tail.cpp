#include "armap/io/dropped_tail.hpp"

#include <algorithm>
#include <array>

#include "armap/io/file_handle.hpp"

namespace armap::io {

std::string with_thousands(std::uint64_t n) {
  std::string digits = std::to_string(n);
  std::string out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i != 0 && (digits.size() - i) % 3 == 0) out.push_back(',');
    out.push_back(digits[i]);
  }
  return out;
}

std::string describe(const DroppedTail& tail, std::string_view record) {
  if (tail.empty()) return {};
  const std::string rec(record);
  std::string what;
  if (tail.zero_bytes == tail.bytes) {
    what = "zero-filled";
  } else {
    what = tail.garbage ? "garbage" : "an incomplete " + rec;
    if (tail.zero_bytes > 0) what += ", then " + with_thousands(tail.zero_bytes) + " zero bytes";
  }
  return with_thousands(tail.bytes) + (tail.bytes == 1 ? " byte" : " bytes") + " after the last complete " + rec +
         " dropped (" + what + ")";
}

std::string describe(const DroppedTail& tail, std::string_view file, std::string_view record) {
  if (tail.empty()) return {};
  return std::string(file) + ": " + describe(tail, record);
}

std::uint64_t trailing_zero_bytes(FileHandle& file, std::uint64_t from, std::uint64_t size) {
  std::array<std::uint8_t, 4096> block{};
  std::uint64_t end = size;
  while (end > from) {
    const std::uint64_t begin = end - std::min<std::uint64_t>(block.size(), end - from);
    const auto n = static_cast<std::size_t>(end - begin);
    file.seek(begin);
    if (file.read(block.data(), n) != n) return 0;  // the file shrank under us: claim nothing
    for (std::size_t i = n; i > 0; --i) {
      if (block[i - 1] != 0) return size - (begin + i);
    }
    end = begin;
  }
  return size - from;
}

DroppedTail make_dropped_tail(FileHandle& file, std::uint64_t offset, std::uint64_t size) {
  DroppedTail tail;
  tail.offset = offset;
  tail.bytes = size > offset ? size - offset : 0;
  tail.zero_bytes = tail.bytes ? trailing_zero_bytes(file, offset, size) : 0;
  return tail;
}

}  // namespace armap::io
