// One lens image as the camera delivered it: encoded bytes (the bundle stores them unmodified as
// camera/<capture id>/lens<k>.jpg or .png, capture-bundle.md).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "armap/types/time.hpp"

namespace armap::camera {

inline constexpr int kLensCount = 4;  // rig.md: cam0..cam3, bit k of a lens mask = lens k

enum class ImageFormat : std::uint8_t { kUnknown, kJpeg, kPng };

// From the first bytes: JPEG starts FF D8 FF (SOI + a marker), PNG with its 8-byte signature.
ImageFormat sniff_image_format(std::span<const std::uint8_t> bytes);
const char* image_extension(ImageFormat format);  // "jpg", "png", "bin"

struct LensImage {
  std::vector<std::uint8_t> bytes;
  ImageFormat format = ImageFormat::kUnknown;
  HostNs delivered_mono_ns = 0;  // when the backend had it (CLOCK_MONOTONIC); the shot's TST comes from the time server
};

// "camera/<capture id>/lens<k>.<ext>", the bundle-relative name of a lens image.
std::string lens_image_path(std::uint32_t capture_id, int lens, ImageFormat format);

}  // namespace armap::camera
