// The two small RS-16 field encodings shared by MSOP and DIFOP (sensors.md §1.2, §1.5).
#include <algorithm>
#include <cmath>

#include "armap/io/byte_order.hpp"
#include "armap/robosense/rs_timestamp.hpp"
#include "armap/sim/sensors/rs16_packet_encoder.hpp"

namespace armap::sim {

std::array<std::uint8_t, 2> encode_rs16_temperature(double temperature_c) {
  // Sign and magnitude in 1/16 degC, 12 bits of magnitude (rs_driver parseTempInLe, ros_rslidar
  // computeTemperature): byte0 = low 5 bits << 3, byte1 = sign << 7 | high 7 bits.
  const long magnitude = std::lround(std::fabs(temperature_c) / 0.0625);
  const auto m = static_cast<std::uint32_t>(std::min(magnitude, 4095L));
  std::array<std::uint8_t, 2> out{};
  out[0] = static_cast<std::uint8_t>((m & 0x1Fu) << 3);
  out[1] = static_cast<std::uint8_t>(((m >> 5) & 0x7Fu) | (temperature_c < 0.0 ? 0x80u : 0x00u));
  return out;
}

// The wire format is the driver's (one encoder beside its parser, so the two cannot drift).
std::array<std::uint8_t, 10> encode_rs16_time(TstUs tst_us) { return robosense::encode_rs_timestamp(tst_us); }

}  // namespace armap::sim
