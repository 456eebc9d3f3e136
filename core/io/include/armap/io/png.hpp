// PNG pictures (the mapper's topview.png, the evaluator's error_topview.png and histograms), over
// Debian's libpng. 8-bit RGB only: every picture armap draws is an opaque chart or map.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace armap::io {

// Writes a width x height 8-bit RGB image, rows top to bottom, 3 bytes per pixel (rgb.size() must
// be width * height * 3). The bytes go to path + ".partial", which is fsynced and renamed over
// `path`, so a crash or a full disk never leaves half a picture under the real name. IoError
// naming the file for an empty or oversized image, a size mismatch, or any libpng/write failure.
void write_png(const std::string& path, int width, int height, std::span<const std::uint8_t> rgb);

// libpng's own limit (PNG_USER_WIDTH_MAX / HEIGHT_MAX default to 1,000,000); far beyond any map.
inline constexpr int kMaxPngSide = 1000000;

}  // namespace armap::io
