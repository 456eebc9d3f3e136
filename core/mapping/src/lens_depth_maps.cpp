#include "armap/mapping/lens_depth_maps.hpp"

#include <cmath>

namespace armap::mapping {

std::optional<KannalaBrandt> lens_at_size(const config::LensConfig& lens, int width, int height) {
  if (width <= 0 || height <= 0 || lens.width <= 0 || lens.height <= 0) return std::nullopt;
  const double sx = static_cast<double>(width) / lens.width, sy = static_cast<double>(height) / lens.height;
  if (std::abs(sx / sy - 1.0) > 0.01) return std::nullopt;
  KannalaBrandt k = lens.intrinsics;
  // Every pixel quantity scales alike (the simulator's --image-scale renders with these).
  k.fx *= sx;
  k.fy *= sy;
  k.cx *= sx;
  k.cy *= sy;
  return k;
}

}  // namespace armap::mapping
