// JPEG images (the camera's lens images, camera/<capture id>/lens<k>.jpg in a capture bundle), over
// Debian's libjpeg-turbo (libjpeg62-turbo-dev).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace armap::io {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // rows top to bottom, 3 bytes per pixel
};

// Baseline JPEG of a width x height 8-bit RGB image (rgb.size() == width * height * 3), quality
// 1..100 (libjpeg's scale), 4:2:0 chroma, the exact integer DCT: the same bytes on every machine
// for the same pixels. std::invalid_argument for a bad size or quality.
std::vector<std::uint8_t> encode_jpeg(int width, int height, std::span<const std::uint8_t> rgb, int quality = 90);

// encode_jpeg written to path + ".tmp", fsynced and renamed over `path` (durable_file.hpp). IoError
// naming the file for a bad size or quality or a failed write.
void write_jpeg(const std::string& path, int width, int height, std::span<const std::uint8_t> rgb, int quality = 90);

// Decodes any JPEG libjpeg reads (baseline or progressive, gray or colour) to 8-bit RGB. Safe on
// hostile bytes: IoError naming `source` for anything that is not a complete, clean JPEG (libjpeg's
// warnings about corrupt or cut data are errors here), more than kMaxJpegPixels pixels, more than
// kMaxJpegScans progressive scans, or a colour space other than gray, RGB or YCbCr.
RgbImage decode_jpeg(std::span<const std::uint8_t> bytes, const std::string& source);
// decode_jpeg of a whole file; IoError also when it cannot be read.
RgbImage read_jpeg(const std::string& path);

// The image's size from its headers alone (what a depth map or a camera model of the image needs),
// with decode_jpeg's checks up to the frame header: IoError naming `source` otherwise.
struct JpegSize {
  int width = 0, height = 0;
};
JpegSize jpeg_size(std::span<const std::uint8_t> bytes, const std::string& source);
JpegSize read_jpeg_size(const std::string& path);

inline constexpr int kMaxJpegSide = 65500;  // the format's own limit
inline constexpr std::size_t kMaxJpegPixels = std::size_t{1} << 26;  // 64 M pixels (192 MB of RGB)
inline constexpr int kMaxJpegScans = 256;  // libjpeg-turbo's advice against progressive-scan floods

}  // namespace armap::io
