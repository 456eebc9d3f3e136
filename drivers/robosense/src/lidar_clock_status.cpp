#include "armap/robosense/lidar_clock_status.hpp"

#include <cstdio>

#include "armap/robosense/rs16_protocol.hpp"

namespace armap::robosense {

const char* to_string(LidarClockState state) {
  switch (state) {
    case LidarClockState::kUnknown:
      return "unknown";
    case LidarClockState::kSynced:
      return "synced";
    case LidarClockState::kNotSynced:
      return "not synced";
  }
  return "invalid";
}

LidarClockStatus assess_lidar_clock(bool difop_seen, std::uint8_t gps_status, int header_year,
                                    const ClockPlausibility& plausible) {
  LidarClockStatus s;
  s.difop_seen = difop_seen;
  s.gps_status = gps_status;
  s.header_year = header_year;
  s.year_plausible = header_year == 0 || (header_year >= plausible.min_year && header_year <= plausible.max_year);
  if (!s.year_plausible || (difop_seen && !(gps_status & kGpsTimeSynced))) {
    s.state = LidarClockState::kNotSynced;
  } else if (difop_seen && header_year != 0) {
    s.state = LidarClockState::kSynced;
  } else {
    s.state = LidarClockState::kUnknown;
  }
  return s;
}

std::string describe(const LidarClockStatus& s) {
  std::string out = to_string(s.state);
  char buf[160];
  if (s.difop_seen) {
    std::snprintf(buf, sizeof buf, ": DIFOP byte 357 = 0x%02X (PPS %s, GPRMC %s, time %s)", s.gps_status,
                  (s.gps_status & kGpsPpsValid) ? "valid" : "missing",
                  (s.gps_status & kGpsGprmcValid) ? "valid" : "missing",
                  (s.gps_status & kGpsTimeSynced) ? "synced" : "not synced");
  } else {
    std::snprintf(buf, sizeof buf, ": no DIFOP yet");
  }
  out += buf;
  if (s.header_year != 0) {
    std::snprintf(buf, sizeof buf, "; header year %d%s", s.header_year,
                  s.year_plausible ? "" : " (implausible: a free-running clock starts at 2017-01-01)");
    out += buf;
  }
  return out;
}

}  // namespace armap::robosense
