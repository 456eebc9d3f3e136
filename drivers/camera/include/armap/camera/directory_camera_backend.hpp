// Lens images from a capture bundle's camera folder: camera/<capture id>/lens<k>.jpg (or .png),
// capture-bundle.md. For replay and simulation: the capture sequence runs unchanged and the
// "camera" delivers what the recorded one did. One lens file is read per poll() call, so a poll
// stays bounded even for 4 x 8.8 MP images.
//
// A lens fails, with the file named, when its image is missing, empty, unreadable, or neither a
// JPEG nor a PNG by its first bytes.
#pragma once

#include <string>

#include "armap/camera/camera_backend.hpp"

namespace armap::camera {

class DirectoryCameraBackend final : public CameraBackend {
 public:
  // `bundle_dir` holds the camera/ folder. Throws std::invalid_argument when it is not a directory.
  explicit DirectoryCameraBackend(std::string bundle_dir);

  void begin(std::uint32_t capture_id, std::uint8_t lens_mask, HostNs trigger_mono_ns, LensFetch& fetch) override;
  void poll(LensFetch& fetch, HostNs now_mono_ns) override;
  void cancel() override { active_ = false; }
  const char* name() const override { return "directory"; }

 private:
  std::string bundle_dir_;
  bool active_ = false;
};

}  // namespace armap::camera
