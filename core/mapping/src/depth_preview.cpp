#include "armap/mapping/depth_preview.hpp"

#include <stdexcept>
#include <string>

#include "armap/render/colour_map.hpp"

namespace armap::mapping {

render::Image depth_preview(std::span<const std::uint16_t> mm, int width, int height, int step, double max_m) {
  if (width <= 0 || height <= 0 || step <= 0 || mm.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    throw std::invalid_argument("depth_preview: " + std::to_string(mm.size()) + " pixels for " + std::to_string(width) +
                                " x " + std::to_string(height) + " at step " + std::to_string(step));
  }
  const int w = (width + step - 1) / step, h = (height + step - 1) / step;
  render::Image im(w, h, render::Rgb{0, 0, 0});
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::uint16_t v = mm[static_cast<std::size_t>(y * step) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x * step)];
      if (v == 0) continue;
      im.set(x, y, render::colour_at(render::ColourMap::kViridis, render::normalise(0.001 * v, 0.0, max_m)));
    }
  }
  return im;
}

}  // namespace armap::mapping
