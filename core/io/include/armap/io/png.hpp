// PNG pictures (the mapper's topview.png, the evaluator's error_topview.png and histograms) and
// 16-bit depth images (the simulator's ground_truth/depth/), over Debian's libpng.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace armap::io {

// Writes a width x height 8-bit RGB image, rows top to bottom, 3 bytes per pixel (rgb.size() must
// be width * height * 3). The bytes go to path + ".partial", which is fsynced and renamed over
// `path`, so a crash or a full disk never leaves half a picture under the real name. IoError
// naming the file for an empty or oversized image, a size mismatch, or any libpng/write failure.
void write_png(const std::string& path, int width, int height, std::span<const std::uint8_t> rgb);

// The same for a 16-bit grayscale image, one value per pixel in host order (stored big-endian, as
// PNG requires). zlib_level 0..9 (1: fast, what the simulator's depth maps use; 6: zlib's default).
void write_png_gray16(const std::string& path, int width, int height, std::span<const std::uint16_t> values,
                      int zlib_level = 6);

struct Gray16Image {
  int width = 0, height = 0;
  std::vector<std::uint16_t> values;  // row-major, host order
};

// Reads a 16-bit grayscale PNG written by anyone. Safe on hostile bytes: IoError naming the file
// for anything but a complete, CRC-clean 16-bit grayscale PNG of at most kMaxPngReadPixels pixels
// (another bit depth or colour type, a cut or corrupt stream, an oversized header).
Gray16Image read_png_gray16(const std::string& path);

// libpng's own limit (PNG_USER_WIDTH_MAX / HEIGHT_MAX default to 1,000,000); far beyond any map.
inline constexpr int kMaxPngSide = 1000000;
// What read_png_gray16 allocates at most: 64 M pixels (128 MB), 7 full-size lens images.
inline constexpr std::size_t kMaxPngReadPixels = std::size_t{1} << 26;

}  // namespace armap::io
