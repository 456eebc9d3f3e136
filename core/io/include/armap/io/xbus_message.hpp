// One Xsens Xbus message and its wire encoding (sensors.md §2.1):
//   FA  BID  MID  LEN  [EXT_LEN u16 BE if LEN == 0xFF]  DATA[len]  CS
// where BID + MID + LEN (+ EXT) + DATA + CS == 0 mod 256.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace armap::io {

inline constexpr std::uint8_t kXbusPreamble = 0xFA;
inline constexpr std::uint8_t kXbusMasterBusId = 0xFF;
inline constexpr std::uint8_t kXbusExtendedLength = 0xFF;
// XS_MAXDATALEN of the Xsens SDK (8192 minus the 7 bytes of an extended header and checksum).
inline constexpr std::size_t kXbusMaxPayload = 8192 - 7;

struct XbusMessage {
  std::uint8_t bus_id = kXbusMasterBusId;
  std::uint8_t mid = 0;
  std::vector<std::uint8_t> payload;
  std::uint64_t stream_offset = 0;  // offset of the preamble byte since the first byte pushed
};

// One message in wire form; extended length is used exactly when the payload has 255 bytes or
// more, as the Xsens SDK does. std::length_error above kXbusMaxPayload.
std::vector<std::uint8_t> xbus_encode(std::uint8_t mid, std::span<const std::uint8_t> payload,
                                      std::uint8_t bus_id = kXbusMasterBusId);
// The same, appended to `out`.
void xbus_encode_append(std::vector<std::uint8_t>& out, std::uint8_t mid, std::span<const std::uint8_t> payload,
                        std::uint8_t bus_id = kXbusMasterBusId);

}  // namespace armap::io
