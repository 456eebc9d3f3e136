#include "armap/io/xbus_file_reader.hpp"

#include <algorithm>

#include "armap/io/byte_order.hpp"

namespace armap::io {

namespace {
constexpr std::size_t kExtendedHeader = 6;  // FA BID MID FF EXT_LEN(2)
}  // namespace

XbusFileReader::XbusFileReader(const std::string& path, std::size_t max_payload)
    : file_(path, FileHandle::Mode::kRead),
      framer_(max_payload),
      max_payload_(std::min(max_payload, std::size_t{65535})),
      chunk_(std::size_t{1} << 16) {
  size_ = file_.size();
  zero_start_ = size_ - trailing_zero_bytes(file_, 0, size_);
  file_.seek(0);
}

bool XbusFileReader::next(XbusMessage& out) {
  for (;;) {
    if (framer_.next(out)) return true;
    if (eof_) {
      if (!settled_) settle_tail();
      return false;
    }
    const std::size_t got = file_.read(chunk_.data(), chunk_.size());
    if (got == 0) {
      eof_ = true;
      framer_.finish();
      continue;
    }
    framer_.push({chunk_.data(), got});
  }
}

void XbusFileReader::settle_tail() {
  settled_ = true;
  const std::uint64_t size = framer_.stream_bytes();
  const std::uint64_t last_end = framer_.last_message_end();
  // The file grew while it was read: the zero run measured at open says nothing about its end.
  const std::uint64_t zero_start = size == size_ ? std::max(zero_start_, last_end) : size;
  const std::uint64_t framer_tail = framer_.truncated_tail_bytes();
  std::uint64_t start = std::min(size - framer_tail, zero_start);
  bool cut_message = framer_tail > 0 && start == size - framer_tail;
  // A message cut short by the zero fill: its preamble lies less than one message before the fill.
  if (zero_start < size && zero_start > last_end) {
    const std::uint64_t from = std::max(last_end, zero_start - std::min(zero_start, kExtendedHeader + max_payload_ + 1));
    std::vector<std::uint8_t> region(static_cast<std::size_t>(zero_start - from) + kExtendedHeader, 0);
    file_.seek(from);
    file_.read(region.data(), static_cast<std::size_t>(zero_start - from));  // the rest stays zero, as in the file
    for (std::size_t i = 0; from + i < start; ++i) {
      if (region[i] != kXbusPreamble) continue;
      std::size_t header = 4, len = region[i + 3];
      if (len == kXbusExtendedLength) {
        header = kExtendedHeader;
        len = load_be16(region.data() + i + 4);
      }
      if (len > max_payload_) continue;
      if (from + i + header + len + 1 > zero_start) {
        start = from + i;
        cut_message = true;
        break;
      }
    }
  }
  tail_ = make_dropped_tail(file_, start, size);
  tail_.garbage = !cut_message && tail_.zero_bytes < tail_.bytes;
  // Everything before the tail that is in no message stays garbage.
  garbage_bytes_ = framer_.garbage_bytes() + framer_tail - tail_.bytes;
}

}  // namespace armap::io
