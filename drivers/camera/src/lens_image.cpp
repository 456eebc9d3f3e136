#include "armap/camera/lens_image.hpp"

namespace armap::camera {

ImageFormat sniff_image_format(std::span<const std::uint8_t> bytes) {
  if (bytes.size() >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF) return ImageFormat::kJpeg;
  static constexpr std::uint8_t kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (bytes.size() >= 8) {
    bool png = true;
    for (int i = 0; i < 8; ++i) png = png && bytes[static_cast<std::size_t>(i)] == kPngSignature[i];
    if (png) return ImageFormat::kPng;
  }
  return ImageFormat::kUnknown;
}

const char* image_extension(ImageFormat format) {
  switch (format) {
    case ImageFormat::kJpeg:
      return "jpg";
    case ImageFormat::kPng:
      return "png";
    case ImageFormat::kUnknown:
      break;
  }
  return "bin";
}

std::string lens_image_path(std::uint32_t capture_id, int lens, ImageFormat format) {
  return "camera/" + std::to_string(capture_id) + "/lens" + std::to_string(lens) + "." + image_extension(format);
}

}  // namespace armap::camera
