// SetSyncSettings (0x2C): N settings of 12 bytes each (sensors.md §2.5; XSP mtibasedevice.cpp
// setSyncSettings, ETH '!BBBBHHHH'):
//   function u8 | line u8 | polarity u8 | triggerOnce u8 | skipFirst u16 | skipFactor u16 |
//   pulseWidth u16 | offset u16 (delay in 100 µs units for SendLatest, FMT1000 datasheet)
// The MTi 1-series only supports SendLatest on In1 or on ReqData (XSP supportedsyncsettings.cpp),
// so that is all this encodes from the rig file.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace armap::xsens {

inline constexpr std::size_t kSyncSettingBytes = 12;

namespace sync_function {
inline constexpr std::uint8_t kSendLatest = 8;
}
namespace sync_line {  // MTi 1-series ("GMT") line codes, XSP synclinegmt.h
inline constexpr std::uint8_t kIn1 = 2;
inline constexpr std::uint8_t kReqData = 6;
}  // namespace sync_line
namespace sync_polarity {
inline constexpr std::uint8_t kRising = 1;
inline constexpr std::uint8_t kFalling = 2;
inline constexpr std::uint8_t kBoth = 3;
}  // namespace sync_polarity

struct SyncSetting {
  std::uint8_t function = sync_function::kSendLatest;
  std::uint8_t line = sync_line::kIn1;
  std::uint8_t polarity = sync_polarity::kRising;
  std::uint8_t trigger_once = 0;
  std::uint16_t skip_first = 0;
  std::uint16_t skip_factor = 0;
  std::uint16_t pulse_width = 0;
  std::uint16_t offset_100us = 0;
  bool operator==(const SyncSetting&) const = default;
};

std::array<std::uint8_t, kSyncSettingBytes> encode_sync_setting(const SyncSetting& s);
// nullopt unless exactly 12 bytes.
std::optional<SyncSetting> parse_sync_setting(std::span<const std::uint8_t> bytes);

// From the rig file's imu.sync words (function "send_latest", line "in1"/"req_data", polarity
// "rising"/"falling"/"both", delay_us a multiple of 100 up to 6 s). Throws std::invalid_argument
// naming the word it cannot map: this is configuration, not the hot path.
SyncSetting sync_setting_from_rig(const std::string& function, const std::string& line, const std::string& polarity,
                                  std::uint32_t delay_us);

}  // namespace armap::xsens
