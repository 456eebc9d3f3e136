// StatusWord (0xE020) bits (sensors.md §2.4, XSP xsstatusflag.h).
#pragma once

#include <cstdint>

namespace armap::xsens::status_bit {

inline constexpr std::uint32_t kSelfTestOk = 1u << 0;
inline constexpr std::uint32_t kOrientationValid = 1u << 1;
inline constexpr std::uint32_t kGnssFix = 1u << 2;
inline constexpr std::uint32_t kNoRotationMask = 3u << 3;
inline constexpr std::uint32_t kExternalClockSynced = 1u << 6;
inline constexpr std::uint32_t kClippingDetected = 1u << 19;
inline constexpr std::uint32_t kSyncInMarker = 1u << 21;  // xsstatusflag.h; ethzasl #75's "bit 22" is SyncOut
inline constexpr std::uint32_t kSyncOutMarker = 1u << 22;

}  // namespace armap::xsens::status_bit
