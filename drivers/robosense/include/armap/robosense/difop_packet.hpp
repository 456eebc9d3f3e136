// RS-16 DIFOP (device information, every 100 ms; sensors.md §1.5): the per-unit vertical angles,
// the return mode, the firmware that decides the distance LSB, and the clock's sync bits.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>

#include "armap/config/rig_config.hpp"
#include "armap/types/time.hpp"

namespace armap::robosense {

enum class DifopStatus : std::uint8_t {
  kOk,
  kWrongLength,      // detail = the length
  kMsopOnDifopPort,  // an MSOP payload where a DIFOP was expected
  kWrongMagic,
  kBadTail,            // bytes 1246..1247 are not 0F F0
  kUnknownReturnMode,  // detail = byte 300 (RS-16 knows 0, 1, 2; a Helios sends 4 for strongest)
};
inline constexpr int kDifopStatusCount = static_cast<int>(DifopStatus::kUnknownReturnMode) + 1;  // the last one

const char* to_string(DifopStatus status);

struct DifopCheck {
  DifopStatus status = DifopStatus::kOk;
  int detail = 0;
  bool ok() const { return status == DifopStatus::kOk; }
};

std::string describe(const DifopCheck& check);

// Why the pitch table cannot be used (the DIFOP itself is still valid).
enum class AnglesProblem : std::uint8_t {
  kNone,
  kUnflashed,   // bytes 1165..1167 all 00 or all FF: old units without angles (ROSRS, rslidar_sdk #20)
  kOutOfRange,  // some |angle| > kMaxPlausibleVerticalDeg
};
const char* to_string(AnglesProblem problem);

// The RS-16 fans its beams over +-15 deg (MAN16 B.7, nominal table sensors.md §1.4); per-unit
// calibration moves them by hundredths of a degree. Beyond 25 deg a table is corrupt.
inline constexpr double kMaxPlausibleVerticalDeg = 25.0;

struct DifopInfo {
  std::uint16_t rpm = 0;  // configured motor speed
  std::array<std::uint8_t, 4> lidar_ip{}, host_ip{};
  std::array<std::uint8_t, 6> mac{};
  std::uint16_t msop_port = 0, msop_dest_port = 0, difop_port = 0, difop_dest_port = 0;
  std::uint16_t fov_start_cdeg = 0, fov_end_cdeg = 0;
  std::array<std::uint8_t, 5> top_firmware{}, bottom_firmware{};
  std::array<std::uint8_t, 6> serial{};
  config::ReturnMode return_mode = config::ReturnMode::kStrongest;
  bool time_valid = false;  // bytes 303..312 hold a valid date
  TstUs time_tst_us = 0;    // the lidar's clock at sending (read as UTC)
  int year = 0;
  std::uint8_t gps_status = 0;  // byte 357: bit0 PPS valid, bit1 GPRMC valid, bit2 time synced
  double realtime_rpm = 0;      // bytes 373..374 / 6
  std::string gprmc;            // bytes 382..467 up to the first NUL / CR / LF (allocates)
  AnglesProblem angles_problem = AnglesProblem::kNone;
  std::array<double, 16> vertical_angles_rad{};  // by laser index; valid when angles_problem == kNone
  // sensors.md §1.2: 1 cm on old top-board firmware (bytes 41..43 = 00 00 00, FF FF FF, 55 AA 5A
  // or E9 01 00, as ros_rslidar decides), else 5 mm.
  double distance_lsb_m = 0.005;

  bool pps_valid() const { return gps_status & 0x01; }
  bool gprmc_valid() const { return gps_status & 0x02; }
  bool time_synced() const { return gps_status & 0x04; }
};

// Checks and decodes. `out` is unspecified unless ok(). The GPRMC copy allocates (DIFOP arrives
// 10 times a second; the MSOP path never calls this).
DifopCheck parse_difop(std::span<const std::uint8_t> bytes, DifopInfo& out);

}  // namespace armap::robosense
