// The camera's USB side (libusb-1.0): find it by the rig's vendor/product id
// (camera.usb_vendor_id / usb_product_id), hear it come and go (hot-plug callbacks where libusb
// supports them on this platform), and reset it (libusb_reset_device) when it hangs, which makes
// the kernel re-enumerate it and its V4L2 nodes come back.
//
// Event handling never blocks: handle_events() runs libusb's loop with a zero timeout; the daemon
// waits on poll_fds() between calls.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

struct libusb_context;

namespace armap::camera {

class UsbError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class UsbCameraLink {
 public:
  // Throws UsbError when libusb cannot start (e.g. no usbfs in a container).
  UsbCameraLink(std::uint16_t vendor_id, std::uint16_t product_id);
  ~UsbCameraLink();
  UsbCameraLink(const UsbCameraLink&) = delete;
  UsbCameraLink& operator=(const UsbCameraLink&) = delete;

  // Whether a device with the ids is attached now ("2e1a:0002 not attached (3 USB devices)").
  bool present(std::string* why) const;
  // Resets the device. A device that re-enumerates during the reset (LIBUSB_ERROR_NOT_FOUND) counts
  // as reset: that is what a reset of a hung device usually looks like.
  bool reset(std::string* why);

  bool hotplug_supported() const;
  // Registers arrival/departure callbacks for the ids (with an arrival for a device already there).
  bool watch_hotplug(std::string* why);
  void handle_events();
  std::vector<int> poll_fds() const;
  std::uint64_t arrivals() const { return arrivals_; }
  std::uint64_t departures() const { return departures_; }

  std::string ids_text() const;  // "2e1a:0002"

  // Called from libusb's hot-plug callback; public only for that C callback.
  void note_hotplug(bool arrived) { ++(arrived ? arrivals_ : departures_); }

 private:
  libusb_context* ctx_ = nullptr;
  std::uint16_t vendor_id_, product_id_;
  int hotplug_handle_ = 0;
  bool hotplug_registered_ = false;
  std::uint64_t arrivals_ = 0, departures_ = 0;
};

}  // namespace armap::camera
