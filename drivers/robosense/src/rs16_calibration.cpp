#include "armap/drivers/robosense/rs16_calibration.hpp"

#include <algorithm>
#include <numeric>

namespace armap::robosense {

const char* to_string(AngleSource source) {
  switch (source) {
    case AngleSource::kNone:
      return "none";
    case AngleSource::kNominal:
      return "nominal (rig file)";
    case AngleSource::kDifop:
      return "DIFOP";
  }
  return "unknown";
}

std::array<std::uint16_t, 16> rings_by_vertical_angle(const std::array<double, 16>& vertical_rad) {
  std::array<int, 16> order{};
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return vertical_rad[static_cast<std::size_t>(a)] < vertical_rad[static_cast<std::size_t>(b)];
  });
  std::array<std::uint16_t, 16> ring{};
  for (std::size_t rank = 0; rank < 16; ++rank) {
    ring[static_cast<std::size_t>(order[rank])] = static_cast<std::uint16_t>(rank);
  }
  return ring;
}

Rs16Calibration make_calibration(const std::array<double, 16>& vertical_rad, double distance_lsb_m,
                                 AngleSource source) {
  Rs16Calibration c;
  c.vertical_rad = vertical_rad;
  c.ring = rings_by_vertical_angle(vertical_rad);
  c.distance_lsb_m = distance_lsb_m;
  c.source = source;
  return c;
}

}  // namespace armap::robosense
