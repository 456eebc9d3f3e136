#include "armap/robosense/rs16_calibration.hpp"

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
  // Insertion sort (stable): std::stable_sort takes a heap buffer, and this runs on every DIFOP.
  std::array<int, 16> order{};
  std::iota(order.begin(), order.end(), 0);
  for (std::size_t i = 1; i < order.size(); ++i) {
    const int v = order[i];
    std::size_t j = i;
    for (; j > 0 && vertical_rad[static_cast<std::size_t>(v)] < vertical_rad[static_cast<std::size_t>(order[j - 1])];
         --j) {
      order[j] = order[j - 1];
    }
    order[j] = v;
  }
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
