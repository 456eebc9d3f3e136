#include "armap/robosense/difop_packet.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "armap/robosense/rs16_protocol.hpp"
#include "armap/robosense/rs_timestamp.hpp"
#include "armap/io/byte_order.hpp"

namespace armap::robosense {

const char* to_string(DifopStatus status) {
  switch (status) {
    case DifopStatus::kOk:
      return "ok";
    case DifopStatus::kWrongLength:
      return "wrong length";
    case DifopStatus::kMsopOnDifopPort:
      return "MSOP on DIFOP port";
    case DifopStatus::kWrongMagic:
      return "wrong magic";
    case DifopStatus::kBadTail:
      return "bad tail";
    case DifopStatus::kUnknownReturnMode:
      return "unknown return mode";
  }
  return "unknown";
}

std::string describe(const DifopCheck& check) {
  switch (check.status) {
    case DifopStatus::kOk:
      return "valid RS-16 DIFOP packet";
    case DifopStatus::kWrongLength:
      return std::to_string(check.detail) + "-byte payload: not an RS-16 DIFOP packet (1248 bytes)";
    case DifopStatus::kMsopOnDifopPort:
      return "MSOP magic (55 AA 05 0A ...) where a DIFOP packet was expected";
    case DifopStatus::kWrongMagic:
      return "wrong magic: bytes 0..7 are not A5 FF 00 5A 11 11 55 55";
    case DifopStatus::kBadTail:
      return "tail bytes 1246..1247 are not 0F F0";
    case DifopStatus::kUnknownReturnMode:
      return "return mode byte 300 = " + std::to_string(check.detail) +
             ": RS-16 knows 0 (dual), 1 (strongest), 2 (last); not an RS-16 DIFOP";
  }
  return "unknown DIFOP status";
}

const char* to_string(AnglesProblem problem) {
  switch (problem) {
    case AnglesProblem::kNone:
      return "none";
    case AnglesProblem::kUnflashed:
      return "vertical angles not flashed (bytes 1165..1167 all 00 or FF)";
    case AnglesProblem::kOutOfRange:
      return "vertical angle beyond 25 deg";
  }
  return "unknown";
}

namespace {

std::uint32_t load_be24(const std::uint8_t* p) {
  return (static_cast<std::uint32_t>(p[0]) << 16) | (static_cast<std::uint32_t>(p[1]) << 8) | p[2];
}

bool old_firmware_with_cm_lsb(const std::uint8_t* top_fw) {
  static constexpr std::uint8_t kOld[4][3] = {
      {0x00, 0x00, 0x00}, {0xFF, 0xFF, 0xFF}, {0x55, 0xAA, 0x5A}, {0xE9, 0x01, 0x00}};
  const std::uint8_t* b = top_fw + 1;  // bytes 41..43
  return std::any_of(std::begin(kOld), std::end(kOld),
                     [&](const std::uint8_t(&o)[3]) { return b[0] == o[0] && b[1] == o[1] && b[2] == o[2]; });
}

}  // namespace

DifopCheck parse_difop(std::span<const std::uint8_t> bytes, DifopInfo& out) {
  if (bytes.size() != kPacketSize) {
    return {DifopStatus::kWrongLength, static_cast<int>(std::min<std::size_t>(bytes.size(), 0x7FFFFFFF))};
  }
  const std::uint8_t* p = bytes.data();
  if (!std::equal(kDifopMagic.begin(), kDifopMagic.end(), p)) {
    if (std::equal(kMsopMagic.begin(), kMsopMagic.end(), p)) return {DifopStatus::kMsopOnDifopPort, 0};
    return {DifopStatus::kWrongMagic, 0};
  }
  if (p[kDifopTailOffset] != kDifopTail0 || p[kDifopTailOffset + 1] != kDifopTail1) return {DifopStatus::kBadTail, 0};
  switch (p[kDifopReturnModeOffset]) {
    case 0x00:
      out.return_mode = config::ReturnMode::kDual;
      break;
    case 0x01:
      out.return_mode = config::ReturnMode::kStrongest;
      break;
    case 0x02:
      out.return_mode = config::ReturnMode::kLast;
      break;
    default:
      return {DifopStatus::kUnknownReturnMode, p[kDifopReturnModeOffset]};
  }
  out.rpm = io::load_be16(p + kDifopRpmOffset);
  std::copy_n(p + kDifopLidarIpOffset, 4, out.lidar_ip.begin());
  std::copy_n(p + kDifopHostIpOffset, 4, out.host_ip.begin());
  std::copy_n(p + kDifopMacOffset, 6, out.mac.begin());
  out.msop_port = io::load_be16(p + kDifopMsopPortOffset);
  out.msop_dest_port = io::load_be16(p + kDifopMsopPortOffset + 2);
  out.difop_port = io::load_be16(p + kDifopDifopPortOffset);
  out.difop_dest_port = io::load_be16(p + kDifopDifopPortOffset + 2);
  out.fov_start_cdeg = io::load_be16(p + kDifopFovStartOffset);
  out.fov_end_cdeg = io::load_be16(p + kDifopFovEndOffset);
  std::copy_n(p + kDifopTopFirmwareOffset, 5, out.top_firmware.begin());
  std::copy_n(p + kDifopBottomFirmwareOffset, 5, out.bottom_firmware.begin());
  std::copy_n(p + kDifopSerialOffset, 6, out.serial.begin());
  RsTimestamp t;
  out.time_valid = parse_rs_timestamp(p + kDifopTimeOffset, t);
  out.time_tst_us = out.time_valid ? t.tst_us : 0;
  out.year = out.time_valid ? t.utc.year : 0;
  out.gps_status = p[kDifopGpsStatusOffset];
  out.realtime_rpm = io::load_be16(p + kDifopRealtimeRpmOffset) / 6.0;
  const auto* g = reinterpret_cast<const char*>(p + kDifopGprmcOffset);
  const std::size_t glen = static_cast<std::size_t>(
      std::find_if(g, g + kDifopGprmcSize, [](char c) { return c == '\0' || c == '\r' || c == '\n'; }) - g);
  out.gprmc.assign(g, glen);
  out.distance_lsb_m = old_firmware_with_cm_lsb(p + kDifopTopFirmwareOffset) ? 0.01 : 0.005;

  const std::uint8_t* pitch = p + kDifopPitchOffset;
  const bool all00 = pitch[0] == 0x00 && pitch[1] == 0x00 && pitch[2] == 0x00;
  const bool allff = pitch[0] == 0xFF && pitch[1] == 0xFF && pitch[2] == 0xFF;
  out.angles_problem = (all00 || allff) ? AnglesProblem::kUnflashed : AnglesProblem::kNone;
  for (int i = 0; i < 16 && out.angles_problem == AnglesProblem::kNone; ++i) {
    // Unsigned magnitudes; lasers 0-7 point down (rs_driver and ros_rslidar both negate i < 8).
    const double deg = load_be24(pitch + 3 * i) * kPitchLsbDeg * (i < 8 ? -1.0 : 1.0);
    if (std::abs(deg) > kMaxPlausibleVerticalDeg) out.angles_problem = AnglesProblem::kOutOfRange;
    out.vertical_angles_rad[static_cast<std::size_t>(i)] = deg * std::numbers::pi / 180.0;
  }
  return {DifopStatus::kOk, 0};
}

}  // namespace armap::robosense
