#include "armap/sim/camera/lens_rays.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

namespace armap::sim {

config::LensConfig scaled_lens(const config::LensConfig& lens, double scale) {
  if (!(scale > 0.0 && scale <= 1.0)) throw std::invalid_argument("image scale must be in (0, 1], got " + std::to_string(scale));
  config::LensConfig out = lens;
  out.width = static_cast<int>(std::lround(lens.width * scale));
  out.height = static_cast<int>(std::lround(lens.height * scale));
  if (out.width < 1 || out.height < 1) {
    throw std::invalid_argument("image scale " + std::to_string(scale) + " leaves lens " + lens.id + " without pixels");
  }
  out.intrinsics.fx *= scale;
  out.intrinsics.fy *= scale;
  out.intrinsics.cx *= scale;
  out.intrinsics.cy *= scale;
  return out;
}

LensRays::LensRays(const KannalaBrandt& intrinsics, int width, int height, const RangeRunner& runner)
    : intrinsics_(intrinsics), width_(width), height_(height) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("lens image size " + std::to_string(width) + " x " + std::to_string(height));
  }
  const FisheyeModel model(intrinsics);
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  rays_.assign(n, Eigen::Vector3f::Zero());
  valid_.assign(n, 0);
  const auto rows = [&](std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v < end; ++v) {
      for (int u = 0; u < width; ++u) {
        const std::optional<Eigen::Vector3d> ray = model.unproject(Eigen::Vector2d(u, static_cast<double>(v)));
        if (!ray) continue;
        const std::size_t i = v * static_cast<std::size_t>(width) + static_cast<std::size_t>(u);
        rays_[i] = ray->cast<float>();
        valid_[i] = 1;
      }
    }
  };
  if (runner) {
    runner(static_cast<std::size_t>(height), rows);
  } else {
    rows(0, static_cast<std::size_t>(height));
  }
  valid_count_ = static_cast<std::size_t>(std::count(valid_.begin(), valid_.end(), 1));
  pixel_angle_rad_ = 1.0 / std::max(std::min(std::abs(intrinsics.fx), std::abs(intrinsics.fy)), 1e-9);
}

}  // namespace armap::sim
