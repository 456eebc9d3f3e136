// Lens images from V4L2 stills: one capture node per lens (lens k on its own /dev/videoN), each a
// V4l2Device streaming MJPEG; after the trigger each lens's first frame exposed after the trigger
// is its still. When a lens hangs, recover() resets the camera over USB (UsbCameraLink) and
// reopens the nodes.
//
// One node per lens is an assumption about the 360 camera (rig.md gives one v4l2_device, the
// first); v4l2_lens_options() numbers the others after it. A camera that multiplexes its lenses on
// one node needs another mapping here, nothing above this backend changes.
#pragma once

#include <memory>
#include <vector>

#include "armap/config/rig_config.hpp"
#include "armap/camera/camera_backend.hpp"
#include "armap/camera/usb_camera_link.hpp"
#include "armap/camera/v4l2_device.hpp"

namespace armap::camera {

// Lens k of the rig at /dev/video(N + k) for the rig's camera.v4l2_device /dev/videoN, with the
// lens's width and height. Throws std::invalid_argument when the path does not end in a number.
std::vector<V4l2Options> v4l2_lens_options(const config::CameraConfig& camera);

class V4l2CameraBackend final : public CameraBackend {
 public:
  // Opens every lens's device (throws V4l2Error naming the first that fails). `usb` may be null
  // (no reset possible); it must outlive the backend.
  explicit V4l2CameraBackend(std::vector<V4l2Options> lenses, UsbCameraLink* usb = nullptr);
  ~V4l2CameraBackend() override;

  void begin(std::uint32_t capture_id, std::uint8_t lens_mask, HostNs trigger_mono_ns, LensFetch& fetch) override;
  void poll(LensFetch& fetch, HostNs now_mono_ns) override;
  void cancel() override { active_ = false; }
  std::span<const int> poll_fds() const override { return fds_; }
  bool recover(std::string* why) override;
  const char* name() const override { return "v4l2"; }

 private:
  void open_all();

  std::vector<V4l2Options> options_;
  UsbCameraLink* usb_;
  std::vector<std::unique_ptr<V4l2Device>> devices_;
  std::vector<int> fds_;
  HostNs trigger_mono_ns_ = 0;
  bool active_ = false;
};

}  // namespace armap::camera
