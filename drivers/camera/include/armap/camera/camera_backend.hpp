// Where lens images come from: V4L2 stills on the rig (v4l2_camera_backend.hpp), a capture
// bundle's camera folder for replay and simulation (directory_camera_backend.hpp). The capture
// sequence above this interface is the same for both.
//
// Backends never block: begin() starts, poll() does a bounded amount of work and returns, and the
// daemon's loop waits on poll_fds() (or its timers) between calls.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>

#include "armap/types/time.hpp"
#include "armap/camera/lens_image.hpp"

namespace armap::camera {

enum class LensState : std::uint8_t {
  kNotRequested,
  kPending,
  kDone,
  kFailed,
};

struct LensSlot {
  LensState state = LensState::kNotRequested;
  LensImage image;  // kDone
  std::string why;  // kFailed: what went wrong, e.g. "camera/7/lens2.jpg: no such file"
};

// The images of one capture as they come in, lens by lens.
struct LensFetch {
  std::uint32_t capture_id = 0;
  std::array<LensSlot, kLensCount> lenses;
  bool pending() const;
  void fail_pending(const std::string& why);  // every kPending lens becomes kFailed with `why`
};

class CameraBackend {
 public:
  virtual ~CameraBackend() = default;
  CameraBackend() = default;
  CameraBackend(const CameraBackend&) = delete;
  CameraBackend& operator=(const CameraBackend&) = delete;

  // Starts collecting capture `capture_id`'s images for the lenses in `lens_mask` (the lenses the
  // time server says fired): those slots become kPending, the others kNotRequested.
  // `trigger_mono_ns` is when HOST_CAM_TRIGGER went out (CLOCK_MONOTONIC): a frame exposed before
  // it is stale. A backend that cannot start at all fails the lenses with a reason.
  virtual void begin(std::uint32_t capture_id, std::uint8_t lens_mask, HostNs trigger_mono_ns, LensFetch& fetch) = 0;
  // Moves pending lenses to kDone or kFailed as their images arrive. Bounded work, never blocks.
  virtual void poll(LensFetch& fetch, HostNs now_mono_ns) = 0;
  // Abandons the capture in progress (the sequence gave up on it).
  virtual void cancel() = 0;
  // Readable when poll() may have progress to make; empty when poll() should simply be called again.
  virtual std::span<const int> poll_fds() const { return {}; }
  // Brings a hung camera back (USB reset, reopen). False with a reason when the backend cannot.
  virtual bool recover(std::string* why);
  virtual const char* name() const = 0;
};

}  // namespace armap::camera
