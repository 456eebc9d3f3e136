#include "armap/io/xbus_message.hpp"

#include <cstring>
#include <stdexcept>
#include <string>

#include "armap/io/byte_order.hpp"

namespace armap::io {

namespace {
constexpr std::size_t kHeader = 4;          // FA BID MID LEN
constexpr std::size_t kExtendedHeader = 6;  // + EXT_LEN
}  // namespace

void xbus_encode_append(std::vector<std::uint8_t>& out, std::uint8_t mid, std::span<const std::uint8_t> payload,
                        std::uint8_t bus_id) {
  if (payload.size() > kXbusMaxPayload) {
    throw std::length_error("xbus_encode: payload of " + std::to_string(payload.size()) +
                            " bytes exceeds the Xbus maximum of 8185");
  }
  const bool extended = payload.size() >= kXbusExtendedLength;
  const std::size_t start = out.size();
  out.resize(start + (extended ? kExtendedHeader : kHeader) + payload.size() + 1);
  std::uint8_t* p = out.data() + start;
  p[0] = kXbusPreamble;
  p[1] = bus_id;
  p[2] = mid;
  std::size_t h = kHeader;
  if (extended) {
    p[3] = kXbusExtendedLength;
    store_be16(p + 4, static_cast<std::uint16_t>(payload.size()));
    h = kExtendedHeader;
  } else {
    p[3] = static_cast<std::uint8_t>(payload.size());
  }
  if (!payload.empty()) std::memcpy(p + h, payload.data(), payload.size());
  std::uint8_t sum = 0;
  for (std::size_t i = 1; i < h + payload.size(); ++i) sum = static_cast<std::uint8_t>(sum + p[i]);
  p[h + payload.size()] = static_cast<std::uint8_t>(-sum);
}

std::vector<std::uint8_t> xbus_encode(std::uint8_t mid, std::span<const std::uint8_t> payload, std::uint8_t bus_id) {
  std::vector<std::uint8_t> out;
  xbus_encode_append(out, mid, payload, bus_id);
  return out;
}

}  // namespace armap::io
