// RS-16 DIFOP packet (sensors.md §1.5). The fields we know are written from the content; every
// other byte is what the real unit in shared/data/real/rs16-washing-house sends (constant facts
// about the device: reserved words, status and diagnostic readings, the COR_STATIC pattern), so a
// decoder tested on simulated DIFOPs sees the same layout as on the real one.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "armap/io/byte_order.hpp"
#include "armap/sim/sensors/rs16_packet_encoder.hpp"

namespace armap::sim {
namespace {

constexpr std::uint8_t kDifopMagic[8] = {0xA5, 0xFF, 0x00, 0x5A, 0x11, 0x11, 0x55, 0x55};

// Constant bytes copied from the real unit's DIFOP, by offset.
constexpr std::uint8_t kCorStaticBase[] = {0x01, 0xFE, 0x00, 0x00};  // 36: + phase lock angle 0
constexpr std::uint8_t kIntensityScaleMode[] = {0x33, 0xC1};         // 290, 291 (MAN16)
constexpr std::uint8_t kZeroCali[] = {0x00, 0x37};                   // 298
constexpr std::uint8_t kSwVersion[] = {0xFF, 0xFF};                  // 301
// 313: status (currents and voltages, MAN16 STATUS 313..330; 331..341 reserved = 0).
constexpr std::uint8_t kStatus[] = {0x0F, 0xE2, 0x80, 0x09, 0xC9, 0xC0, 0x06, 0x9C, 0x16,
                                    0xA0, 0x27, 0xEB, 0x3A, 0x93, 0x48, 0x32, 0x53, 0xE1};
constexpr std::uint8_t kDiagTemperatures12[] = {0x1E, 0x80, 0x1C, 0xC0};                  // 358
constexpr std::uint8_t kDiagTemperature5[] = {0x90, 0xE1, 0x30, 0x61, 0x30, 0x51, 0x01};  // 366
constexpr std::uint8_t kDiagTail[] = {0x00, 0x02, 0x6E, 0x5F, 0x00, 0x00, 0x00};          // 375

template <std::size_t N>
void put_bytes(std::array<std::uint8_t, kRs16PacketBytes>& out, std::size_t offset, const std::uint8_t (&bytes)[N]) {
  std::memcpy(out.data() + offset, bytes, N);
}

constexpr std::size_t kRpmOffset = 8, kLidarIpOffset = 10, kHostIpOffset = 14, kMacOffset = 18;
constexpr std::size_t kMsopLocalPortOffset = 24, kMsopDestPortOffset = 26;
constexpr std::size_t kDifopLocalPortOffset = 28, kDifopDestPortOffset = 30;
constexpr std::size_t kFovStartOffset = 32, kFovEndOffset = 34;
constexpr std::size_t kTopFirmwareOffset = 40, kBottomFirmwareOffset = 45;
constexpr std::size_t kSerialNumberOffset = 292, kReturnModeOffset = 300, kTimeOffset = 303;
constexpr std::size_t kGpsStatusOffset = 357;
constexpr std::size_t kDiagTemperature3Offset = 362, kDiagTemperature4Offset = 364;
constexpr std::size_t kRealTimeRpmOffset = 373;
constexpr std::size_t kGprmcOffset = 382, kGprmcBytes = 86;
constexpr std::size_t kCorStaticOffset = 468, kCorStaticEnd = 1165;  // 41 x (16 x 0x02, 0x00)
constexpr std::size_t kVerticalAnglesOffset = 1165;
constexpr std::size_t kReserved4Offset = 1213, kTailOffset = 1246;  // reserved4 = 0xFF
// Same value as the MSOP's bytes 40..41 (see rs16_msop_encoder.cpp).
constexpr double kSecondTemperatureAboveC = 2.5;

// DIFOP temperatures are the MSOP's two bytes in the other order (real unit: MSOP A8 22, DIFOP
// 22 A8 for the same 69.3 degC), i.e. rs_driver's parseTempInBe.
void put_temperature_be(std::uint8_t* p, double temperature_c) {
  const auto le = encode_rs16_temperature(temperature_c);
  p[0] = le[1];
  p[1] = le[0];
}

}  // namespace

std::array<std::uint8_t, kRs16PacketBytes> encode_difop(const Rs16DifopContent& content) {
  std::array<std::uint8_t, kRs16PacketBytes> out{};
  std::memcpy(out.data(), kDifopMagic, sizeof kDifopMagic);
  put_bytes(out, 36, kCorStaticBase);
  put_bytes(out, 290, kIntensityScaleMode);
  put_bytes(out, 298, kZeroCali);
  put_bytes(out, 301, kSwVersion);
  put_bytes(out, 313, kStatus);
  put_bytes(out, 358, kDiagTemperatures12);
  put_bytes(out, 366, kDiagTemperature5);
  put_bytes(out, 375, kDiagTail);
  for (std::size_t i = kCorStaticOffset; i < kCorStaticEnd; ++i) {
    out[i] = ((i - kCorStaticOffset) % 17 == 16) ? 0x00 : 0x02;
  }
  std::fill(out.begin() + kReserved4Offset, out.begin() + kTailOffset, std::uint8_t{0xFF});

  io::store_be16(&out[kRpmOffset], content.rpm);
  std::copy(content.lidar_ip.begin(), content.lidar_ip.end(), out.begin() + kLidarIpOffset);
  std::copy(content.host_ip.begin(), content.host_ip.end(), out.begin() + kHostIpOffset);
  std::copy(content.mac.begin(), content.mac.end(), out.begin() + kMacOffset);
  // Source ports equal destination ports on this rig (rig.md), as on the real unit (2244, 2244).
  io::store_be16(&out[kMsopLocalPortOffset], content.msop_port);
  io::store_be16(&out[kMsopDestPortOffset], content.msop_port);
  io::store_be16(&out[kDifopLocalPortOffset], content.difop_port);
  io::store_be16(&out[kDifopDestPortOffset], content.difop_port);
  io::store_be16(&out[kFovStartOffset], content.fov_start_centideg);
  io::store_be16(&out[kFovEndOffset], content.fov_end_centideg);
  std::copy(content.top_firmware.begin(), content.top_firmware.end(), out.begin() + kTopFirmwareOffset);
  std::copy(content.bottom_firmware.begin(), content.bottom_firmware.end(), out.begin() + kBottomFirmwareOffset);
  std::copy(content.serial_number.begin(), content.serial_number.end(), out.begin() + kSerialNumberOffset);
  out[kReturnModeOffset] = content.return_mode;
  const auto time = encode_rs16_time(content.time_tst_us);
  std::copy(time.begin(), time.end(), out.begin() + kTimeOffset);
  out[kGpsStatusOffset] = content.gps_status;
  put_temperature_be(&out[kDiagTemperature3Offset], content.temperature_c);
  put_temperature_be(&out[kDiagTemperature4Offset], content.temperature_c + kSecondTemperatureAboveC);
  // MAN16 p.48: real-time rpm = (256 * b373 + b374) / 6.
  const long rpm6 = std::lround(content.real_time_rpm * 6.0);
  io::store_be16(&out[kRealTimeRpmOffset], static_cast<std::uint16_t>(std::clamp(rpm6, 0L, 65535L)));
  const std::size_t n = std::min(content.gprmc.size(), kGprmcBytes);
  std::memcpy(&out[kGprmcOffset], content.gprmc.data(), n);  // zero padded like the real unit
  // 16 x 3-byte unsigned BE magnitudes in 0.0001 deg; the sign is implied by the laser index
  // (0..7 down, 8..15 up), as rs_driver and ros_rslidar read it.
  for (std::size_t i = 0; i < 16; ++i) {
    const long v = std::lround(std::fabs(content.vertical_angles_deg[i]) * 10000.0);
    io::store_be24(&out[kVerticalAnglesOffset + 3 * i], static_cast<std::uint32_t>(std::clamp(v, 0L, 0xFFFFFFL)));
  }
  out[kTailOffset] = 0x0F;
  out[kTailOffset + 1] = 0xF0;
  return out;
}

}  // namespace armap::sim
