// MTData2 data identifiers (sensors.md §2.4, XSP xsdataidentifier.h):
//   bits 15..11 group, 15..4 group + type, 3..2 coordinate frame, 1..0 number format.
// The parser matches on the type (id & 0xFFF0) and reads frame and format from the low bits.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace armap::xsens {

// Data types without the frame and format bits.
namespace data_type {
inline constexpr std::uint16_t kTemperature = 0x0810;
inline constexpr std::uint16_t kUtcTime = 0x1010;
inline constexpr std::uint16_t kPacketCounter = 0x1020;
inline constexpr std::uint16_t kItow = 0x1030;
inline constexpr std::uint16_t kSampleTimeFine = 0x1060;
inline constexpr std::uint16_t kSampleTimeCoarse = 0x1070;
inline constexpr std::uint16_t kQuaternion = 0x2010;
inline constexpr std::uint16_t kRotationMatrix = 0x2020;
inline constexpr std::uint16_t kEulerAngles = 0x2030;
inline constexpr std::uint16_t kBaroPressure = 0x3010;
inline constexpr std::uint16_t kDeltaV = 0x4010;
inline constexpr std::uint16_t kAcceleration = 0x4020;
inline constexpr std::uint16_t kFreeAcceleration = 0x4030;
inline constexpr std::uint16_t kAccelerationHr = 0x4040;
inline constexpr std::uint16_t kAltitudeEllipsoid = 0x5020;
inline constexpr std::uint16_t kPositionEcef = 0x5030;
inline constexpr std::uint16_t kLatLon = 0x5040;
inline constexpr std::uint16_t kGnssPvtData = 0x7010;
inline constexpr std::uint16_t kGnssSatInfo = 0x7020;
inline constexpr std::uint16_t kRateOfTurn = 0x8020;
inline constexpr std::uint16_t kDeltaQ = 0x8030;
inline constexpr std::uint16_t kRateOfTurnHr = 0x8040;
inline constexpr std::uint16_t kMagneticField = 0xC020;
inline constexpr std::uint16_t kVelocityXyz = 0xD010;
inline constexpr std::uint16_t kStatusByte = 0xE010;
inline constexpr std::uint16_t kStatusWord = 0xE020;
}  // namespace data_type

// Low two bits of a data id.
enum class NumberFormat : std::uint8_t { kFloat32 = 0, kFixed1220 = 1, kFixed1632 = 2, kFloat64 = 3 };
// Bits 3..2: the earth frame orientation outputs refer to (0x0 ENU is the factory default).
enum class CoordinateFrame : std::uint8_t { kEnu = 0, kNed = 1, kNwu = 2, kReserved = 3 };

constexpr std::uint16_t data_type_of(std::uint16_t data_id) { return data_id & 0xFFF0; }
constexpr NumberFormat number_format_of(std::uint16_t data_id) { return static_cast<NumberFormat>(data_id & 0x3); }
constexpr CoordinateFrame coordinate_frame_of(std::uint16_t data_id) {
  return static_cast<CoordinateFrame>((data_id >> 2) & 0x3);
}

// Bytes one component takes in each format (FP16.32 is 6 bytes, sensors.md §2.4).
constexpr std::size_t component_bytes(NumberFormat f) {
  switch (f) {
    case NumberFormat::kFloat32:
    case NumberFormat::kFixed1220:
      return 4;
    case NumberFormat::kFixed1632:
      return 6;
    case NumberFormat::kFloat64:
      return 8;
  }
  return 0;
}

// "Quaternion", "RateOfTurn", ...; "" for a type this parser does not know.
std::string_view data_type_name(std::uint16_t type);
std::string_view number_format_name(NumberFormat f);        // "float32", "fixed12.20", ...
std::string_view coordinate_frame_name(CoordinateFrame f);  // "ENU", "NED", "NWU", "reserved"

}  // namespace armap::xsens
