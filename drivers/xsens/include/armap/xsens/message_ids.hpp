// Xbus message ids the MTi-3 session and emulator use (sensors.md §2.3; XSP xsxbusmessageid.h,
// ETH mtdef.py MID). Every request is acknowledged with MID + 1 (ETH write_ack).
#pragma once

#include <cstdint>
#include <string_view>

namespace armap::xsens::mid {

inline constexpr std::uint8_t kReqDid = 0x00;
inline constexpr std::uint8_t kDeviceId = 0x01;
inline constexpr std::uint8_t kGoToMeasurement = 0x10;
inline constexpr std::uint8_t kGoToMeasurementAck = 0x11;
inline constexpr std::uint8_t kReqFirmwareRevision = 0x12;
inline constexpr std::uint8_t kFirmwareRevision = 0x13;
inline constexpr std::uint8_t kSetSyncSettings = 0x2C;
inline constexpr std::uint8_t kSyncSettings = 0x2D;
inline constexpr std::uint8_t kGoToConfig = 0x30;
inline constexpr std::uint8_t kGoToConfigAck = 0x31;
inline constexpr std::uint8_t kMtData2 = 0x36;
inline constexpr std::uint8_t kWakeUp = 0x3E;
inline constexpr std::uint8_t kWakeUpAck = 0x3F;
inline constexpr std::uint8_t kReset = 0x40;
inline constexpr std::uint8_t kResetAck = 0x41;
inline constexpr std::uint8_t kError = 0x42;
inline constexpr std::uint8_t kSetOutputConfiguration = 0xC0;
inline constexpr std::uint8_t kOutputConfiguration = 0xC1;

constexpr std::uint8_t ack_of(std::uint8_t request) { return static_cast<std::uint8_t>(request + 1); }

// "GoToConfig", "MTData2", ...; "" when not listed above.
std::string_view name(std::uint8_t id);

}  // namespace armap::xsens::mid
