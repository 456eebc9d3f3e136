// What turns an RS-16 channel into a beam: the per-laser vertical angles (from DIFOP, or the rig
// file's nominal ones as a flagged fallback), the ring order they imply, and the distance LSB.
#pragma once

#include <array>
#include <cstdint>

namespace armap::robosense {

enum class AngleSource : std::uint8_t {
  kNone,     // nothing known yet: points must not be emitted
  kNominal,  // rig file's nominal_vertical_angles_deg: a warning-level fallback (sensors.md §1.5)
  kDifop,    // the unit's own calibration
};
const char* to_string(AngleSource source);

struct Rs16Calibration {
  std::array<double, 16> vertical_rad{};  // by laser index 0..15
  std::array<std::uint16_t, 16> ring{};   // by laser index: rank of the vertical angle, 0 = lowest
  double distance_lsb_m = 0.005;          // 5 mm (1 cm on old firmware, sensors.md §1.2)
  AngleSource source = AngleSource::kNone;

  friend bool operator==(const Rs16Calibration&, const Rs16Calibration&) = default;
};

// Ring = rank of the vertical angle (rs_driver ChanAngles::genUserChan, sensors.md §1.4), ties by
// laser index; for the RS-16 lasers 0-7 become rings 0-7 and lasers 8-15 rings 15..8.
std::array<std::uint16_t, 16> rings_by_vertical_angle(const std::array<double, 16>& vertical_rad);

Rs16Calibration make_calibration(const std::array<double, 16>& vertical_rad, double distance_lsb_m, AngleSource source);

}  // namespace armap::robosense
