// Validation of one RS-16 MSOP payload and the header fields every later step needs.
//
// A packet is accepted only if everything checkable is right (sensors.md §1.2, §1.7): exactly
// 1248 bytes, the 8-byte magic, FF EE at the start of all 12 blocks, azimuths 0..35999 that sweep
// less than one turn, a valid header date and the 00 FF tail. Anything else is rejected with a
// reason and no points, because a partly valid packet is how garbage points get into a map.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>

#include "armap/types/time.hpp"

namespace armap::robosense {

enum class MsopStatus : std::uint8_t {
  kOk,
  kWrongLength,      // detail = the length
  kVelodynePacket,   // 1206 bytes: a Velodyne VLP-16 data packet
  kHeliosMagic,      // 55 AA 05 5A: a RoboSense Helios MSOP, not an RS-16
  kDifopOnMsopPort,  // a DIFOP payload where an MSOP was expected
  kWrongMagic,       // anything else in bytes 0..7
  kBadBlockFlag,     // detail = block index
  kBadAzimuth,       // detail = block index; azimuth > 35999
  kAzimuthSweep,     // the 12 block azimuths sweep a full turn or more
  kBadHeaderTime,    // bytes 20..29 are no valid date
  kBadTail,          // bytes 1246..1247 are not 00 FF
  kWaitingForDifop,  // stream level: no DIFOP angles yet and nominal angles not allowed
};
inline constexpr int kMsopStatusCount = static_cast<int>(MsopStatus::kWaitingForDifop) + 1;  // the last one

const char* to_string(MsopStatus status);

struct MsopCheck {
  MsopStatus status = MsopStatus::kOk;
  int detail = 0;  // see MsopStatus
  bool ok() const { return status == MsopStatus::kOk; }
};

// One sentence for humans, e.g. "1206-byte payload: a Velodyne VLP-16 packet, not RS-16 MSOP
// (1248 bytes)". Allocates; for logs and tools, not for the hot path.
std::string describe(const MsopCheck& check);

struct MsopHeader {
  TstUs tst_us = 0;            // header time = time of the packet's first firing (MAN16 App. A)
  int year = 0;                // full year of the header date (2017 = free-running clock, sensors.md §1.2)
  std::uint32_t sequence = 0;  // bytes 1242..1245, +1 per packet
  double temperature_c = 0;
  std::array<std::uint16_t, 12> azimuth_cdeg{};  // per block, 0.01 deg
};

// Checks `bytes` and fills `out` (unspecified unless ok()). Pure; no allocation.
MsopCheck parse_msop_header(std::span<const std::uint8_t> bytes, MsopHeader& out);

}  // namespace armap::robosense
