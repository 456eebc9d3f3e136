#include "armap/mapping/lens_depth_maps.hpp"

#include <cmath>
#include <fstream>
#include <vector>

namespace armap::mapping {

std::optional<std::pair<int, int>> jpeg_size(std::span<const std::uint8_t> b) {
  if (b.size() < 4 || b[0] != 0xFF || b[1] != 0xD8) return std::nullopt;  // SOI
  std::size_t at = 2;
  while (at + 4 <= b.size()) {
    if (b[at] != 0xFF) return std::nullopt;  // segments follow one another; anything else is damage
    const std::uint8_t marker = b[at + 1];
    if (marker == 0xFF) {  // fill byte
      ++at;
      continue;
    }
    if (marker == 0xD8 || marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {  // no length
      at += 2;
      continue;
    }
    if (marker == 0xD9 || marker == 0xDA) return std::nullopt;  // end, or the scan before any frame header
    const std::size_t length = (std::size_t{b[at + 2]} << 8) | b[at + 3];
    if (length < 2) return std::nullopt;
    const bool frame = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (frame) {
      if (length < 8 || at + 9 > b.size()) return std::nullopt;
      const int height = (b[at + 5] << 8) | b[at + 6], width = (b[at + 7] << 8) | b[at + 8];
      if (width == 0 || height == 0) return std::nullopt;  // a DNL-sized height: not written by cameras we know
      return std::pair<int, int>{width, height};
    }
    at += 2 + length;
  }
  return std::nullopt;
}

std::optional<std::pair<int, int>> jpeg_file_size(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::vector<std::uint8_t> head(256 * 1024);
  in.read(reinterpret_cast<char*>(head.data()), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return jpeg_size(head);
}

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
