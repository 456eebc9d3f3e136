#include "armap/camera/directory_camera_backend.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace armap::camera {
namespace {

// Reads a whole file; false with the reason (errno text) when it cannot.
bool read_file(const std::filesystem::path& path, std::vector<std::uint8_t>& out, std::string& why) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    why = std::strerror(errno);
    return false;
  }
  f.seekg(0, std::ios::end);
  const std::streamoff size = f.tellg();
  f.seekg(0, std::ios::beg);
  if (size < 0) {
    why = "cannot tell its size";
    return false;
  }
  out.resize(static_cast<std::size_t>(size));
  if (size > 0 && !f.read(reinterpret_cast<char*>(out.data()), size)) {
    why = "short read";
    return false;
  }
  return true;
}

}  // namespace

DirectoryCameraBackend::DirectoryCameraBackend(std::string bundle_dir) : bundle_dir_(std::move(bundle_dir)) {
  if (!std::filesystem::is_directory(bundle_dir_)) {
    throw std::invalid_argument("directory camera: '" + bundle_dir_ + "' is not a directory");
  }
}

void DirectoryCameraBackend::begin(std::uint32_t capture_id, std::uint8_t lens_mask, HostNs /*trigger_mono_ns*/,
                                   LensFetch& fetch) {
  fetch = LensFetch{};
  fetch.capture_id = capture_id;
  for (int k = 0; k < kLensCount; ++k) {
    if ((lens_mask >> k) & 1) fetch.lenses[static_cast<std::size_t>(k)].state = LensState::kPending;
  }
  active_ = true;
}

void DirectoryCameraBackend::poll(LensFetch& fetch, HostNs now_mono_ns) {
  if (!active_) return;
  for (int k = 0; k < kLensCount; ++k) {
    LensSlot& slot = fetch.lenses[static_cast<std::size_t>(k)];
    if (slot.state != LensState::kPending) continue;
    // The bundle may hold either encoding (capture-bundle.md: "JPEG (or PNG)").
    std::string tried;
    for (const ImageFormat format : {ImageFormat::kJpeg, ImageFormat::kPng}) {
      const std::string rel = lens_image_path(fetch.capture_id, k, format);
      const std::filesystem::path path = std::filesystem::path(bundle_dir_) / rel;
      std::error_code ec;
      if (!std::filesystem::is_regular_file(path, ec)) {
        tried += tried.empty() ? rel : " nor " + rel;
        continue;
      }
      std::string why;
      if (!read_file(path, slot.image.bytes, why)) {
        slot.state = LensState::kFailed;
        slot.why = rel + ": " + why;
      } else if (slot.image.bytes.empty()) {
        slot.state = LensState::kFailed;
        slot.why = rel + ": empty file";
      } else if ((slot.image.format = sniff_image_format(slot.image.bytes)) != format) {
        slot.state = LensState::kFailed;
        slot.why = rel + ": not a " + (format == ImageFormat::kJpeg ? "JPEG" : "PNG") + " (first bytes)";
        slot.image = LensImage{};
      } else {
        slot.state = LensState::kDone;
        slot.image.delivered_mono_ns = now_mono_ns;
      }
      break;
    }
    if (slot.state == LensState::kPending) {
      slot.state = LensState::kFailed;
      slot.why = "no image: neither " + tried + " exists";
    }
    return;  // one lens per call keeps each poll short
  }
  active_ = false;
}

}  // namespace armap::camera
