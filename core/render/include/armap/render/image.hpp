// An 8-bit RGB raster, rows top to bottom: what the renderers draw into and io::write_png writes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace armap::render {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

inline constexpr Rgb kWhite{255, 255, 255};
inline constexpr Rgb kBlack{0, 0, 0};
inline constexpr Rgb kGrey{150, 150, 150};
inline constexpr Rgb kLightGrey{225, 225, 225};

class Image {
 public:
  // std::invalid_argument for a side outside 1..20000 (a picture, not a data set).
  Image(int width, int height, Rgb background = kWhite);

  int width() const { return width_; }
  int height() const { return height_; }
  // Pixels outside the image are ignored, so shapes may cross the border.
  void set(int x, int y, Rgb c);
  Rgb at(int x, int y) const;  // std::out_of_range outside
  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }
  // Filled rectangle [x0, x1] x [y0, y1], clipped.
  void fill_rect(int x0, int y0, int x1, int y1, Rgb c);
  // width * height * 3 bytes, as io::write_png takes them.
  std::span<const std::uint8_t> pixels() const { return rgb_; }

 private:
  int width_, height_;
  std::vector<std::uint8_t> rgb_;
};

inline constexpr int kMaxImageSide = 20000;

}  // namespace armap::render
