// Why a CAN frame is not one of the time server's frames, and a counter of those reasons.
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace armap::timeserver {

enum class TsFrameError : std::uint8_t {
  kNone,
  kErrorFrame,        // SocketCAN error frame (CAN_ERR_FLAG): a bus problem, not data
  kExtendedId,        // 29-bit id: the bus is classic CAN 2.0A, 11-bit ids only
  kRemoteFrame,       // RTR: the time server never requests data
  kUnknownId,         // an 11-bit id the rig file assigns no frame
  kWrongDlc,          // DLC differs from rig.md's table (8, or 2 for HOST_CAM_TRIGGER)
  kOffsetOutOfRange,  // "µs since the last PPS edge" > 999999
  kReservedNotZero,   // the u16 rig.md fixes at 0 (TS_CAM_FIRED, TS_STATUS bytes 2..3) is not 0
  kTstOutOfRange,     // TS_PPS TST >= 2^63 µs: not representable as TstUs, and no real time
};
inline constexpr int kTsFrameErrorCount = 9;

// Short stable names for logs and health reports: "none", "error-frame", "extended-id",
// "remote-frame", "unknown-id", "wrong-dlc", "offset-out-of-range", "reserved-not-zero",
// "tst-out-of-range".
const char* to_string(TsFrameError error);

// Malformed frames counted by reason. The daemon reports these; nothing is thrown.
class TsFrameErrorCounts {
 public:
  void add(TsFrameError error) { ++counts_[static_cast<std::size_t>(error)]; }
  std::uint64_t count(TsFrameError error) const { return counts_[static_cast<std::size_t>(error)]; }
  // Every reason except kNone.
  std::uint64_t total() const;
  // "wrong-dlc 3, unknown-id 1" (reasons with a count > 0, in enum order), or "none".
  std::string summary() const;

 private:
  std::array<std::uint64_t, kTsFrameErrorCount> counts_{};
};

}  // namespace armap::timeserver
