// Builds RS-16 MSOP and DIFOP payloads byte for byte as ../shared/research/sensors.md §1.2 and
// §1.5 describe them (and as the real capture in shared/data/real/rs16-washing-house shows).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "armap/types/time.hpp"

namespace armap::sim {

inline constexpr std::size_t kRs16PacketBytes = 1248;
inline constexpr int kRs16BlocksPerPacket = 12;
inline constexpr int kRs16ChannelsPerBlock = 32;  // 2 firing sequences x 16 lasers (single return)
inline constexpr std::uint16_t kRs16NoReturn = 0xFFFF;
inline constexpr double kRs16DistanceLsbM = 0.005;

struct Rs16Channel {
  std::uint16_t distance = kRs16NoReturn;  // LSB 5 mm, 0xFFFF = no return
  std::uint8_t reflectivity = 0;
};

struct Rs16Block {
  std::uint16_t azimuth_centideg = 0;  // 0..35999
  std::array<Rs16Channel, kRs16ChannelsPerBlock> channels{};
};

struct Rs16MsopContent {
  TstUs header_tst_us = 0;  // time of the first firing in the packet (MAN16 App. A)
  double temperature_c = 45.0;
  std::uint32_t packet_index = 0;  // bytes 1242..1245, +1 per packet
  std::array<Rs16Block, kRs16BlocksPerPacket> blocks{};
};

struct Rs16DifopContent {
  std::uint16_t rpm = 600;
  std::array<std::uint8_t, 4> lidar_ip{192, 168, 1, 200};
  std::array<std::uint8_t, 4> host_ip{192, 168, 1, 102};
  std::array<std::uint8_t, 6> mac{0x40, 0x2c, 0x76, 0x00, 0x00, 0x01};
  std::uint16_t msop_port = 6699;
  std::uint16_t difop_port = 7788;
  std::uint16_t fov_start_centideg = 0, fov_end_centideg = 36000;
  std::array<std::uint8_t, 5> top_firmware{0x06, 0x30, 0x00, 0x54, 0x00};
  std::array<std::uint8_t, 5> bottom_firmware{0x08, 0x00, 0x0c, 0x02, 0xa0};
  std::array<std::uint8_t, 6> serial_number{};
  std::uint8_t return_mode = 0x01;               // 0 dual, 1 strongest, 2 last
  TstUs time_tst_us = 0;                         // UTC_TIME field
  std::uint8_t gps_status = 0x07;                // bit0 PPS valid, bit1 GPRMC valid, bit2 time synced
  double real_time_rpm = 600.0;                  // bytes 373..374 = rpm * 6
  std::array<double, 16> vertical_angles_deg{};  // by laser index; 0..7 negative, 8..15 positive
  std::string gprmc;                             // up to 86 ASCII bytes
  double temperature_c = 45.0;                   // written into the diagnostic temperatures (bytes 362..365)
};

std::array<std::uint8_t, kRs16PacketBytes> encode_msop(const Rs16MsopContent& content);
std::array<std::uint8_t, kRs16PacketBytes> encode_difop(const Rs16DifopContent& content);

// "$GPRMC,hhmmss.00,A,...,ddmmyy,..*CS" for the second that starts at tst_us (what the time
// server sends the lidars), with a valid NMEA checksum.
std::string make_gprmc(TstUs tst_us);

// NMEA 0183 checksum: XOR of the characters between '$' and '*' (both excluded).
std::uint8_t nmea_checksum(std::string_view sentence);

// The 2-byte temperature field of MSOP bytes 38..39 in rs_driver's parseTempInLe format
// (sensors.md §1.2): byte0 bits 7..3 = low 5 bits, byte1 bit 7 = sign, bits 6..0 = high 7 bits,
// 0.0625 degC per LSB (sign and magnitude). 69.3 degC -> A8 22 as on the real unit.
std::array<std::uint8_t, 2> encode_rs16_temperature(double temperature_c);

// The 10-byte RSTimestampYMD of MSOP bytes 20..29 and DIFOP 303..312: year-2000, month, day,
// hour, minute, second, ms u16 BE, us u16 BE, in UTC from TST (armap::utc_from_tst).
std::array<std::uint8_t, 10> encode_rs16_time(TstUs tst_us);

}  // namespace armap::sim
