// Is the lidar's clock TST? rig.md: both lidars get PPS + GPRMC from the time server, so their
// header time is TST; a unit that was never synced free-runs from 2017-01-01 00:00:00 (sensors.md
// §1.2, rslidar_sdk #210). This is reported as state, never silently used as TST.
#pragma once

#include <cstdint>
#include <string>

namespace armap::robosense {

enum class LidarClockState : std::uint8_t {
  kUnknown,    // no DIFOP yet and the header year looks plausible: cannot tell
  kSynced,     // DIFOP byte 357 says synced to UTC and the header year is plausible
  kNotSynced,  // DIFOP says not synced, or the header year is implausible (2017 = free-running)
};
const char* to_string(LidarClockState state);

struct ClockPlausibility {
  int min_year = 2018;  // an earlier header year: a free-running clock (README "Clock state")
  int max_year = 2100;  // a later one: a corrupt GPRMC, not time
};

struct LidarClockStatus {
  LidarClockState state = LidarClockState::kUnknown;
  bool difop_seen = false;
  std::uint8_t gps_status = 0;  // DIFOP byte 357 (bit0 PPS, bit1 GPRMC, bit2 synced)
  int header_year = 0;          // of the last accepted MSOP header; 0 = none yet
  bool year_plausible = true;
};

// header_year 0 means no MSOP seen yet.
LidarClockStatus assess_lidar_clock(bool difop_seen, std::uint8_t gps_status, int header_year,
                                    const ClockPlausibility& plausible = {});

// "not synced: DIFOP byte 357 = 0x00 (no PPS, no GPRMC, not synced); header year 2017 (free-running clock)"
std::string describe(const LidarClockStatus& status);

}  // namespace armap::robosense
