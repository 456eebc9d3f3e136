// Test-local Xbus framer and MTData2 parser (sensors.md §2.1, §2.4), independent of the encoder.
#pragma once

#include <cstdint>
#include <vector>

#include "test_bytes.hpp"

namespace armap::sim::test {

struct XbusMessage {
  std::size_t offset = 0;  // of the preamble in the stream
  std::uint8_t mid = 0;
  std::vector<std::uint8_t> payload;
  bool checksum_ok = false;
};

struct XbusFramerResult {
  std::vector<XbusMessage> messages;  // good and bad (checksum_ok = false)
  std::size_t skipped_bytes = 0;      // bytes outside any frame (garbage)
};

// Scans for FA FF MID LEN [EXT] DATA CS. A frame whose checksum fails is reported and scanning
// resumes right after it (its length field is trusted: the encoders never corrupt LEN).
inline XbusFramerResult frame_xbus(const std::vector<std::uint8_t>& s) {
  XbusFramerResult r;
  std::size_t i = 0;
  while (i < s.size()) {
    if (s[i] != 0xFA || i + 4 > s.size() || s[i + 1] != 0xFF) {
      ++r.skipped_bytes;
      ++i;
      continue;
    }
    std::size_t len = s[i + 3], header = 4;
    if (len == 0xFF) {
      if (i + 6 > s.size()) break;
      len = be16(&s[i + 4]);
      header = 6;
    }
    if (i + header + len + 1 > s.size()) break;
    std::uint8_t sum = 0;
    for (std::size_t k = i + 1; k < i + header + len + 1; ++k) sum = static_cast<std::uint8_t>(sum + s[k]);
    XbusMessage m;
    m.offset = i;
    m.mid = s[i + 2];
    m.payload.assign(s.begin() + static_cast<std::ptrdiff_t>(i + header),
                     s.begin() + static_cast<std::ptrdiff_t>(i + header + len));
    m.checksum_ok = sum == 0;
    r.messages.push_back(std::move(m));
    i += header + len + 1;
  }
  return r;
}

struct MtData2Packet {
  std::uint16_t data_id = 0;
  std::uint8_t size = 0;
  const std::uint8_t* data = nullptr;
};

// Splits an MTData2 payload into its packets; false if the sizes do not add up.
inline bool parse_mtdata2(const std::vector<std::uint8_t>& payload, std::vector<MtData2Packet>& out) {
  out.clear();
  std::size_t i = 0;
  while (i + 3 <= payload.size()) {
    MtData2Packet p;
    p.data_id = be16(&payload[i]);
    p.size = payload[i + 2];
    if (i + 3 + p.size > payload.size()) return false;
    p.data = &payload[i + 3];
    out.push_back(p);
    i += 3 + p.size;
  }
  return i == payload.size();
}

}  // namespace armap::sim::test
