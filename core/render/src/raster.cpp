#include "armap/render/raster.hpp"

#include <cstdlib>

namespace armap::render {

void draw_line(Image& image, int x0, int y0, int x1, int y1, Rgb c, int width) {
  const int lo = -(width - 1) / 2;
  const int hi = width / 2;
  const int dx = std::abs(x1 - x0), sx = x0 < x1 ? 1 : -1;
  const int dy = -std::abs(y1 - y0), sy = y0 < y1 ? 1 : -1;
  int err = dx + dy;
  for (;;) {
    if (width <= 1) {
      image.set(x0, y0, c);
    } else {
      image.fill_rect(x0 + lo, y0 + lo, x0 + hi, y0 + hi, c);
    }
    if (x0 == x1 && y0 == y1) break;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x0 += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y0 += sy;
    }
  }
}

}  // namespace armap::render
