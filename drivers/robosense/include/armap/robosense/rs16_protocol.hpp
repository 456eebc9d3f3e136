// RS-LiDAR-16 wire constants: byte offsets, magics, timing. Every number cites
// ../shared/research/sensors.md (§1.2 MSOP, §1.3 timing, §1.4 geometry, §1.5 DIFOP).
// Offsets are 0-based into the 1248-byte UDP payload; multi-byte fields are big-endian.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace armap::robosense {

// §1.1: MSOP and DIFOP payloads are both exactly 1248 bytes.
inline constexpr std::size_t kPacketSize = 1248;
// A Velodyne VLP-16 data packet is 1206 bytes: the one foreign lidar payload worth naming.
inline constexpr std::size_t kVelodyneDataPacketSize = 1206;

// ---- MSOP (§1.2) ------------------------------------------------------------------------------
inline constexpr std::array<std::uint8_t, 8> kMsopMagic = {0x55, 0xAA, 0x05, 0x0A, 0x5A, 0xA5, 0x50, 0xA0};
// The Helios family (Helios-16P, real capture helios16p-nebula) starts 55 AA 05 5A.
inline constexpr std::array<std::uint8_t, 4> kHeliosMsopMagic = {0x55, 0xAA, 0x05, 0x5A};
inline constexpr std::size_t kMsopTimeOffset = 20;         // RSTimestampYMD, 10 bytes
inline constexpr std::size_t kMsopTemperatureOffset = 38;  // 2 bytes, parseTempInLe
inline constexpr std::size_t kMsopFirstBlockOffset = 42;
inline constexpr std::size_t kBlockSize = 100;
inline constexpr int kBlocksPerPacket = 12;
inline constexpr int kChannelsPerBlock = 32;
inline constexpr int kLasers = 16;
inline constexpr int kPointsPerPacket = kBlocksPerPacket * kChannelsPerBlock;  // 384
inline constexpr std::size_t kChannelSize = 3;                                 // distance u16 + reflectivity u8
inline constexpr std::size_t kBlockChannelsOffset = 4;                         // after FF EE + azimuth
inline constexpr std::uint8_t kBlockFlag0 = 0xFF, kBlockFlag1 = 0xEE;
inline constexpr std::size_t kMsopSequenceOffset = 1242;  // u32 packet counter ("index" in rs_driver)
inline constexpr std::size_t kMsopTailOffset = 1246;
inline constexpr std::uint8_t kMsopTail0 = 0x00, kMsopTail1 = 0xFF;
inline constexpr std::uint16_t kAzimuthUnitsPerTurn = 36000;  // azimuth in 0.01 deg, 0..35999
inline constexpr std::uint16_t kNoReturn = 0xFFFF;            // distance field: no return
inline constexpr double kTemperatureLsbC = 0.0625;

// ---- timing (§1.3, MAN16 App. A) ------------------------------------------------------------
inline constexpr std::int32_t kLaserFiringStepNs = 2800;  // between lasers of one sequence
inline constexpr std::int32_t kSequenceNs = 55500;        // one firing sequence of all 16 lasers
// rs_driver: an azimuth step between blocks above 100 (1 deg) is the FOV blind zone; the
// interpolation then uses the theoretical step instead of the measured one.
inline constexpr std::uint16_t kBlindZoneAzimuthStep = 100;

// ---- geometry (§1.4) ------------------------------------------------------------------------
inline constexpr double kLensOffsetRxM = 0.03825;  // lens centre to rotation axis

// ---- DIFOP (§1.5) ---------------------------------------------------------------------------
inline constexpr std::array<std::uint8_t, 8> kDifopMagic = {0xA5, 0xFF, 0x00, 0x5A, 0x11, 0x11, 0x55, 0x55};
inline constexpr std::size_t kDifopRpmOffset = 8;
inline constexpr std::size_t kDifopLidarIpOffset = 10;
inline constexpr std::size_t kDifopHostIpOffset = 14;
inline constexpr std::size_t kDifopMacOffset = 18;
inline constexpr std::size_t kDifopMsopPortOffset = 24;   // local, then dest at 26
inline constexpr std::size_t kDifopDifopPortOffset = 28;  // local, then dest at 30
inline constexpr std::size_t kDifopFovStartOffset = 32;
inline constexpr std::size_t kDifopFovEndOffset = 34;
inline constexpr std::size_t kDifopTopFirmwareOffset = 40;     // 5 bytes
inline constexpr std::size_t kDifopBottomFirmwareOffset = 45;  // 5 bytes
inline constexpr std::size_t kDifopSerialOffset = 292;         // 6 bytes
inline constexpr std::size_t kDifopReturnModeOffset = 300;     // 0 dual, 1 strongest, 2 last
inline constexpr std::size_t kDifopTimeOffset = 303;           // RSTimestampYMD, as in MSOP
inline constexpr std::size_t kDifopGpsStatusOffset = 357;      // bit0 PPS, bit1 GPRMC, bit2 synced
inline constexpr std::size_t kDifopRealtimeRpmOffset = 373;    // u16, rpm x 6
inline constexpr std::size_t kDifopGprmcOffset = 382;          // 86 bytes of ASCII
inline constexpr std::size_t kDifopGprmcSize = 86;
inline constexpr std::size_t kDifopPitchOffset = 1165;  // 16 x u24, 0.0001 deg, lasers 0-7 negative
inline constexpr std::size_t kDifopTailOffset = 1246;
inline constexpr std::uint8_t kDifopTail0 = 0x0F, kDifopTail1 = 0xF0;
inline constexpr double kPitchLsbDeg = 0.0001;
inline constexpr std::uint8_t kGpsPpsValid = 0x01, kGpsGprmcValid = 0x02, kGpsTimeSynced = 0x04;

}  // namespace armap::robosense
