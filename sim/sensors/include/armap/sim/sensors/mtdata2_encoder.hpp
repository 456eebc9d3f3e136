// The MTData2 message our MTi-3 configuration produces (rig.md "IMU behaviour", sensors.md §2.4):
// PacketCounter, SampleTimeFine, Quaternion, Acceleration, RateOfTurn, StatusWord, all float32,
// in that order, each as `DataID u16 BE | size u8 | data` (big-endian values).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace armap::sim {

inline constexpr std::uint8_t kXbusMidMtData2 = 0x36;
inline constexpr std::uint16_t kXdiPacketCounter = 0x1020;
inline constexpr std::uint16_t kXdiSampleTimeFine = 0x1060;
inline constexpr std::uint16_t kXdiQuaternion = 0x2010;    // float32, ENU
inline constexpr std::uint16_t kXdiAcceleration = 0x4020;  // float32, m/s^2, includes gravity
inline constexpr std::uint16_t kXdiRateOfTurn = 0x8020;    // float32, rad/s
inline constexpr std::uint16_t kXdiStatusWord = 0xE020;

// StatusWord bits (sensors.md §2.4, xsstatusflag.h).
inline constexpr std::uint32_t kStatusSelfTestOk = 1u << 0;
inline constexpr std::uint32_t kStatusOrientationValid = 1u << 1;
inline constexpr std::uint32_t kStatusSyncInMarker = 1u << 21;

struct Mti3Sample {
  std::uint16_t packet_counter = 0;
  std::uint32_t sample_time_fine = 0;  // 10 kHz ticks of the IMU clock
  std::array<float, 4> quaternion_wxyz{1, 0, 0, 0};
  std::array<float, 3> acceleration_m_s2{};  // specific force, sensor (base) frame
  std::array<float, 3> rate_of_turn_rad_s{};
  std::uint32_t status_word = 0;
};

// MTData2 payload, 68 bytes: 6 packets of 3-byte header + 2, 4, 16, 12, 12, 4 data bytes.
std::vector<std::uint8_t> encode_mtdata2_payload(const Mti3Sample& sample);

}  // namespace armap::sim
