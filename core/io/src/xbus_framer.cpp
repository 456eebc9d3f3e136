#include "armap/io/xbus_framer.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "armap/io/byte_order.hpp"

namespace armap::io {

namespace {
constexpr std::size_t kHeader = 4;          // FA BID MID LEN
constexpr std::size_t kExtendedHeader = 6;  // + EXT_LEN
}  // namespace

XbusFramer::XbusFramer(std::size_t max_payload) : max_payload_(std::min(max_payload, std::size_t{65535})) {}

void XbusFramer::discard(std::size_t n) {
  buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(n));
  sums_.erase(sums_.begin(), sums_.begin() + static_cast<std::ptrdiff_t>(n));
  base_ += n;
  head_ -= n;
}

void XbusFramer::push(std::span<const std::uint8_t> bytes) {
  if (finished_) throw std::logic_error("XbusFramer::push after finish()");
  // Dropping consumed bytes only once they dominate keeps the cost of the memmove linear overall,
  // and the buffer's capacity settles at about one push plus one message.
  if (head_ != 0 && head_ >= buf_.size() / 2) discard(head_);
  buf_.insert(buf_.end(), bytes.begin(), bytes.end());
  std::uint8_t sum = sums_.back();
  for (std::uint8_t b : bytes) {
    sum = static_cast<std::uint8_t>(sum + b);
    sums_.push_back(sum);
  }
}

void XbusFramer::finish() { finished_ = true; }

std::uint64_t XbusFramer::truncated_tail_bytes() const { return tail_start_ ? stream_bytes() - *tail_start_ : 0; }

bool XbusFramer::next(XbusMessage& out) {
  for (;;) {
    const std::size_t size = buf_.size();
    if (head_ >= size) return false;
    const std::uint8_t* data = buf_.data();
    const void* pre = std::memchr(data + head_, kXbusPreamble, size - head_);
    const std::size_t p =
        pre == nullptr ? size : static_cast<std::size_t>(static_cast<const std::uint8_t*>(pre) - data);
    // Bytes skipped while a possible tail is pending are settled when a message proves them garbage.
    if (!tail_start_) garbage_bytes_ += p - head_;
    head_ = p;
    if (p == size) return false;

    const std::size_t avail = size - p;
    std::size_t header = kHeader;
    std::size_t len = 0;
    bool complete = avail >= kHeader;
    if (complete) {
      len = data[p + 3];
      if (len == kXbusExtendedLength) {
        header = kExtendedHeader;
        complete = avail >= kExtendedHeader;
        if (complete) len = load_be16(data + p + 4);
      }
    }
    if (complete && len > max_payload_) {
      if (!tail_start_) ++garbage_bytes_;
      ++head_;
      continue;
    }
    if (complete) complete = avail >= header + len + 1;
    if (!complete) {
      if (!finished_) return false;
      // At the end of the stream this candidate can never complete.
      if (!tail_start_) tail_start_ = base_ + p;
      ++head_;
      continue;
    }

    const std::size_t total = header + len + 1;
    if (sums_[p + total] != sums_[p + 1]) {  // bytes after the preamble must sum to 0 mod 256
      ++bad_checksums_;
      if (!tail_start_) ++garbage_bytes_;
      ++head_;
      continue;
    }
    if (tail_start_) {
      garbage_bytes_ += base_ + p - *tail_start_;
      tail_start_.reset();
    }
    out.bus_id = data[p + 1];
    out.mid = data[p + 2];
    out.payload.assign(data + p + header, data + p + header + len);
    out.stream_offset = base_ + p;
    ++messages_;
    head_ = p + total;
    last_message_end_ = base_ + head_;
    return true;
  }
}

}  // namespace armap::io
