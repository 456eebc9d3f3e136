// Typed values of one MTData2 (0x36) message (sensors.md §2.4). A fixed-size struct: parsing
// writes into it without allocating, and `present` says which packets the message carried (a
// message need not hold every configured output, MTi manual §5.3.3).
#pragma once

#include <array>
#include <cstdint>

#include "armap/xsens/data_id.hpp"

namespace armap::xsens {

// One bit per data type the parser decodes.
enum class Field : std::uint8_t {
  kTemperature,
  kUtcTime,
  kPacketCounter,
  kItow,
  kSampleTimeFine,
  kSampleTimeCoarse,
  kQuaternion,
  kRotationMatrix,
  kEulerAngles,
  kBaroPressure,
  kDeltaV,
  kAcceleration,
  kFreeAcceleration,
  kAccelerationHr,
  kAltitudeEllipsoid,
  kPositionEcef,
  kLatLon,
  kGnssPvtData,
  kGnssSatInfo,
  kRateOfTurn,
  kDeltaQ,
  kRateOfTurnHr,
  kMagneticField,
  kVelocityXyz,
  kStatusByte,
  kStatusWord,
  kCount
};
constexpr std::uint32_t field_bit(Field f) { return std::uint32_t{1} << static_cast<unsigned>(f); }

// N real components as sent, widened to double (exact for all four formats: float32 and both
// fixed-point formats fit a double's 53-bit mantissa), with the format and frame bits of the id.
template <std::size_t N>
struct Components {
  std::array<double, N> value{};
  NumberFormat format = NumberFormat::kFloat32;
  CoordinateFrame frame = CoordinateFrame::kEnu;
};

// UtcTime (0x1010), 12 bytes: u32 ns, u16 year, u8 month, day, hour, minute, second, flags
// (ETH '!LHBBBBBB'; flags bit 2 = valid UTC, XGO UTCTime.IsValid).
struct UtcTime {
  std::uint32_t nanoseconds = 0;
  std::uint16_t year = 0;
  std::uint8_t month = 0, day = 0, hour = 0, minute = 0, second = 0;
  std::uint8_t flags = 0;
};

// GnssPvtData (0x7010), 94 bytes, the u-blox NAV-PVT subset the MTi-G forwards (XGO
// GNSSPVTData). Only GNSS models send it; the MTi-3 never does. Units as the receiver gives them.
struct GnssPvtData {
  std::uint32_t itow_ms = 0;
  std::uint16_t year = 0;
  std::uint8_t month = 0, day = 0, hour = 0, minute = 0, second = 0;
  std::uint8_t valid = 0;
  std::uint32_t time_accuracy_ns = 0;
  std::int32_t nano_ns = 0;
  std::uint8_t fix_type = 0, flags = 0, num_sv = 0, reserved1 = 0;
  std::int32_t lon_1e7_deg = 0, lat_1e7_deg = 0;
  std::int32_t height_mm = 0, height_msl_mm = 0;
  std::uint32_t horizontal_accuracy_mm = 0, vertical_accuracy_mm = 0;
  std::int32_t vel_north_mm_s = 0, vel_east_mm_s = 0, vel_down_mm_s = 0, ground_speed_mm_s = 0;
  std::int32_t heading_motion_1e5_deg = 0;
  std::uint32_t speed_accuracy_mm_s = 0, heading_accuracy = 0;
  std::uint32_t heading_vehicle_1e5_deg = 0;
  std::array<std::uint16_t, 7> dop_0_01{};  // GDOP PDOP TDOP VDOP HDOP NDOP EDOP
};

// GnssSatInfo (0x7020): an 8-byte header then num_svs 4-byte entries (gnssId, svId, cno, flags).
// The entries are counted and size-checked, not kept.
struct GnssSatInfo {
  std::uint32_t itow_ms = 0;
  std::uint8_t num_svs = 0;
  std::array<std::uint8_t, 3> reserved{};
};

struct Mtdata2Values {
  std::uint32_t present = 0;  // field_bit()s of the packets this message carried
  bool has(Field f) const { return (present & field_bit(f)) != 0; }

  std::uint16_t packet_counter = 0;    // +1 per message, wraps at 65536
  std::uint32_t sample_time_fine = 0;  // 10 kHz ticks of the IMU's clock, wraps at 2^32 on an MTi-3
  std::uint32_t sample_time_coarse_s = 0;
  std::uint32_t itow_ms = 0;
  UtcTime utc_time;

  Components<4> quaternion;        // q0 (w) q1 q2 q3, Hamilton, sensor to earth frame
  Components<9> rotation_matrix;   // a..i as sent
  Components<3> euler_angles_deg;  // roll, pitch, yaw
  Components<3> delta_v_m_s;
  Components<3> acceleration_m_s2;  // specific force, gravity included
  Components<3> free_acceleration_m_s2;
  Components<3> acceleration_hr_m_s2;
  Components<3> rate_of_turn_rad_s;
  Components<4> delta_q;
  Components<3> rate_of_turn_hr_rad_s;
  Components<3> magnetic_field_au;  // normalised to the local field
  Components<1> temperature_c;
  std::uint32_t baro_pressure_pa = 0;

  Components<2> lat_lon_deg;
  Components<1> altitude_ellipsoid_m;
  Components<3> position_ecef_m;
  Components<3> velocity_m_s;
  GnssPvtData gnss_pvt;
  GnssSatInfo gnss_sat_info;

  std::uint8_t status_byte = 0;   // bits 0..7 of the status word
  std::uint32_t status_word = 0;  // bit layout: status_word.hpp
};

}  // namespace armap::xsens
