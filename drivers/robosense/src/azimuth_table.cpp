#include "azimuth_table.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include "armap/robosense/rs16_protocol.hpp"

namespace armap::robosense::detail {

const CosSin* azimuth_cos_sin_table() {
  static const std::vector<CosSin> table = [] {
    std::vector<CosSin> t(kAzimuthUnitsPerTurn);
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double a = static_cast<double>(i) * 0.01 * std::numbers::pi / 180.0;
      t[i] = {static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a))};
    }
    return t;
  }();
  return table.data();
}

}  // namespace armap::robosense::detail
