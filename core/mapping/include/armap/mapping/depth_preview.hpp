// A picture of a depth map a browser shows (report.html): a 16-bit millimetre PNG displays as
// near-black, so the preview colours the range (viridis, near dark, far yellow, up to max_m) on a
// black "no depth", every `step`-th pixel of every `step`-th row.
#pragma once

#include <cstdint>
#include <span>

#include "armap/render/image.hpp"

namespace armap::mapping {

// std::invalid_argument for a size that does not match or a step of 0.
render::Image depth_preview(std::span<const std::uint16_t> mm, int width, int height, int step = 4, double max_m = 10.0);

}  // namespace armap::mapping
