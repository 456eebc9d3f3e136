// The device's Error message (MID 0x42): one code byte, sometimes followed by more bytes on newer
// firmware (kept as `extra_bytes`). Codes and texts from ETH mtdef.py MID.ErrorCodes
// (0x03 0x04 0x1E 0x20 0x21 0x28) and XSP xsresultvalue.h / XGO errorcode.go (the rest, the same
// numbers as the SDK's XRV_* values 0..42).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace armap::xsens {

namespace error_code {
inline constexpr std::uint8_t kInvalidPeriod = 0x03;
inline constexpr std::uint8_t kInvalidMessage = 0x04;
inline constexpr std::uint8_t kTimerOverflow = 0x1E;
inline constexpr std::uint8_t kBaudRateInvalid = 0x20;
inline constexpr std::uint8_t kInvalidParameter = 0x21;
inline constexpr std::uint8_t kDeviceError = 0x28;
inline constexpr std::uint8_t kDataOverflow = 0x29;
inline constexpr std::uint8_t kBufferOverflow = 0x2A;
}  // namespace error_code

struct DeviceError {
  bool valid = false;  // false: an empty Error payload
  std::uint8_t code = 0;
  std::size_t extra_bytes = 0;
};

DeviceError parse_device_error(std::span<const std::uint8_t> payload);
// "invalid parameter" etc.; "unknown error code" for codes no source lists.
std::string_view device_error_text(std::uint8_t code);
// "device error 0x21 (invalid parameter)".
std::string describe(const DeviceError& e);
// Data and buffer overflow are notices the device sends while measuring, not answers to a request
// (XSP MidReplyObject::isReplyFor ignores XRV_DATAOVERFLOW).
constexpr bool is_asynchronous_notice(std::uint8_t code) {
  return code == error_code::kDataOverflow || code == error_code::kBufferOverflow;
}

}  // namespace armap::xsens
