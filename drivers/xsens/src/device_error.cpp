#include "armap/xsens/device_error.hpp"

#include <cstdio>

namespace armap::xsens {

DeviceError parse_device_error(std::span<const std::uint8_t> payload) {
  DeviceError e;
  if (payload.empty()) return e;
  e.valid = true;
  e.code = payload[0];
  e.extra_bytes = payload.size() - 1;
  return e;
}

std::string_view device_error_text(std::uint8_t code) {
  switch (code) {
    case 0x00:
      return "no error";
    case 0x01:
      return "no bus communication possible";
    case 0x02:
      return "bus not ready";
    case error_code::kInvalidPeriod:
      return "invalid period";
    case error_code::kInvalidMessage:
      return "invalid message (not valid or not implemented)";
    case 0x10:
      return "bus init failed: a slave did not respond to WaitForSetBID";
    case 0x11:
      return "bus init failed: incorrect answer after WaitForSetBID";
    case 0x12:
      return "bus init failed: Motion Trackers still undetected after four scans";
    case 0x14:
      return "SetBID failed: no reply";
    case 0x15:
      return "SetBID failed: other than SetBIDAck received";
    case 0x18:
      return "measurement failed: period too short to collect all data";
    case 0x19:
      return "measurement failed: Motion Tracker answered with other than SlaveData";
    case 0x1A:
      return "measurement failed: data exceeds 255 bytes";
    case 0x1B:
    case 0x1C:
      return "measurement failed: timer overflow";
    case 0x1D:
      return "measurement failed: no correct response from Motion Tracker";
    case error_code::kTimerOverflow:
      return "timer overflow during measurement";
    case error_code::kBaudRateInvalid:
      return "baud rate out of the valid range";
    case error_code::kInvalidParameter:
      return "invalid parameter";
    case 0x23:
      return "TX PC buffer is full";
    case 0x24:
      return "TX PC buffer overflow, cannot fit full message";
    case error_code::kDeviceError:
      return "device error, try updating the firmware";
    case error_code::kDataOverflow:
      return "data overflow: more data than the baud rate can carry";
    case error_code::kBufferOverflow:
      return "sample buffer overflow during a communication outage";
    default:
      return "unknown error code";
  }
}

std::string describe(const DeviceError& e) {
  if (!e.valid) return "device error message without a code byte";
  char buf[96];
  std::snprintf(buf, sizeof buf, "device error 0x%02X (", static_cast<unsigned>(e.code));
  std::string s = buf;
  s += device_error_text(e.code);
  s += ")";
  if (e.extra_bytes != 0) s += " + " + std::to_string(e.extra_bytes) + " extra bytes";
  return s;
}

}  // namespace armap::xsens
