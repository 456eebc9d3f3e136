#include "armap/camera/camera_backend.hpp"

namespace armap::camera {

bool LensFetch::pending() const {
  for (const LensSlot& s : lenses) {
    if (s.state == LensState::kPending) return true;
  }
  return false;
}

void LensFetch::fail_pending(const std::string& why) {
  for (LensSlot& s : lenses) {
    if (s.state != LensState::kPending) continue;
    s.state = LensState::kFailed;
    s.why = why;
  }
}

bool CameraBackend::recover(std::string* why) {
  if (why) *why = std::string(name()) + " backend has no way to reset the camera";
  return false;
}

}  // namespace armap::camera
