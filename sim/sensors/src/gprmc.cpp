// The $GPRMC sentence the time server sends to the lidars with each PPS (sensors.md §1.6, §4).
#include <cstdio>

#include "armap/sim/sensors/rs16_packet_encoder.hpp"

namespace armap::sim {

std::uint8_t nmea_checksum(std::string_view sentence) {
  std::uint8_t cs = 0;
  std::size_t i = (!sentence.empty() && sentence[0] == '$') ? 1 : 0;
  for (; i < sentence.size() && sentence[i] != '*'; ++i) cs ^= static_cast<std::uint8_t>(sentence[i]);
  return cs;
}

std::string make_gprmc(TstUs tst_us) {
  // The second that starts at or before tst_us: the PPS edge begins it, and the GPRMC that follows
  // names it (our time server sends the current second, sensors.md §4, so the lidar needs no
  // +1 s correction). Position: a fixed nominal antenna position (the simulated scenes have no
  // geodetic reference); speed 0, course empty, mode A (autonomous, NMEA 2.3).
  const UtcDateTime utc = utc_from_tst(tst_us);
  char body[96];
  std::snprintf(body, sizeof body, "$GPRMC,%02d%02d%02d.00,A,4807.03800,N,01131.00000,E,0.000,,%02d%02d%02d,,,A",
                utc.hour, utc.minute, utc.second, utc.day, utc.month, utc.year % 100);
  std::string sentence(body);
  char tail[8];
  std::snprintf(tail, sizeof tail, "*%02X", static_cast<unsigned>(nmea_checksum(sentence)));
  return sentence + tail;
}

}  // namespace armap::sim
