// The ray of every pixel of one lens, in its optical frame (z forward, x right, y down), from the
// rig's fisheye model (armap::FisheyeModel::unproject at each pixel centre). Worked out once per
// lens and image size and reused for every capture: the unprojection (Newton per pixel, ~90 ns)
// would otherwise cost as much as casting the ray.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "armap/config/rig_config.hpp"
#include "armap/types/kannala_brandt.hpp"
#include "armap/types/range_runner.hpp"

namespace armap::sim {

// A lens at a fraction of its size: width and height rounded, fx, fy, cx, cy multiplied by
// `scale` (0 < scale <= 1), distortion unchanged. std::invalid_argument for a scale out of range
// or a size that rounds to zero.
config::LensConfig scaled_lens(const config::LensConfig& lens, double scale);

class LensRays {
 public:
  // std::invalid_argument for a non-positive size. Rows are unprojected through `runner` (empty:
  // on this thread); the rays are the same either way.
  LensRays(const KannalaBrandt& intrinsics, int width, int height, const RangeRunner& runner = {});

  int width() const { return width_; }
  int height() const { return height_; }
  const KannalaBrandt& intrinsics() const { return intrinsics_; }
  // Pixel index = row * width + column.
  bool valid(std::size_t pixel) const { return valid_[pixel] != 0; }
  // The unit ray of a valid pixel (undefined for one outside the field of view).
  const Eigen::Vector3f& ray(std::size_t pixel) const { return rays_[pixel]; }
  // How many pixels lie inside the model's field of view.
  std::size_t valid_count() const { return valid_count_; }
  // The angle one pixel spans along its ray's radial direction at the image centre, rad (1 / f):
  // the footprint of a pixel at range r is about r times this.
  double pixel_angle_rad() const { return pixel_angle_rad_; }

 private:
  KannalaBrandt intrinsics_;
  int width_, height_;
  std::vector<Eigen::Vector3f> rays_;
  std::vector<unsigned char> valid_;
  std::size_t valid_count_ = 0;
  double pixel_angle_rad_ = 0.0;
};

}  // namespace armap::sim
