// DeviceID (0x01) and FirmwareRevision (0x13) answers (sensors.md §2.3, ETH mtdef.py).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace armap::xsens {

// DeviceID: u32 BE (4 bytes on the MTi 1-series; newer firmware may send 8, the low word last).
std::optional<std::uint32_t> parse_device_id(std::span<const std::uint8_t> payload);

struct FirmwareRevision {
  std::uint8_t major = 0, minor = 0, revision = 0;
  std::optional<std::uint32_t> build;  // present on newer firmware (11-byte answer)
  std::optional<std::uint32_t> svn;
  std::string text() const;  // "1.2.3" or "1.2.3 build 45 rev 678"
};
// 3 bytes major minor revision, optionally + u32 build + u32 svn revision.
std::optional<FirmwareRevision> parse_firmware_revision(std::span<const std::uint8_t> payload);

}  // namespace armap::xsens
