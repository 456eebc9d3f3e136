#include "armap/camera/usb_camera_link.hpp"

#include <libusb-1.0/libusb.h>

#include <cstdio>

namespace armap::camera {
namespace {

std::string usb_error(int code) { return std::string(libusb_error_name(code)) + " (" + libusb_strerror(code) + ")"; }

int LIBUSB_CALL on_hotplug(libusb_context*, libusb_device*, libusb_hotplug_event event, void* user) {
  static_cast<UsbCameraLink*>(user)->note_hotplug(event == LIBUSB_HOTPLUG_EVENT_DEVICE_ARRIVED);
  return 0;  // stay registered
}

}  // namespace

UsbCameraLink::UsbCameraLink(std::uint16_t vendor_id, std::uint16_t product_id)
    : vendor_id_(vendor_id), product_id_(product_id) {
  const int r = libusb_init(&ctx_);
  if (r != 0) {
    ctx_ = nullptr;
    throw UsbError("USB camera " + ids_text() + ": libusb_init: " + usb_error(r));
  }
}

UsbCameraLink::~UsbCameraLink() {
  if (ctx_ == nullptr) return;
  if (hotplug_registered_) libusb_hotplug_deregister_callback(ctx_, hotplug_handle_);
  libusb_exit(ctx_);
}

std::string UsbCameraLink::ids_text() const {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%04x:%04x", vendor_id_, product_id_);
  return buf;
}

bool UsbCameraLink::present(std::string* why) const {
  libusb_device** list = nullptr;
  const ssize_t n = libusb_get_device_list(ctx_, &list);
  if (n < 0) {
    if (why) *why = "USB camera " + ids_text() + ": libusb_get_device_list: " + usb_error(static_cast<int>(n));
    return false;
  }
  bool found = false;
  for (ssize_t i = 0; i < n && !found; ++i) {
    libusb_device_descriptor d{};
    if (libusb_get_device_descriptor(list[i], &d) == 0) found = d.idVendor == vendor_id_ && d.idProduct == product_id_;
  }
  libusb_free_device_list(list, 1);
  if (!found && why) *why = "USB camera " + ids_text() + " not attached (" + std::to_string(n) + " USB devices seen)";
  return found;
}

bool UsbCameraLink::reset(std::string* why) {
  libusb_device_handle* h = libusb_open_device_with_vid_pid(ctx_, vendor_id_, product_id_);
  if (h == nullptr) {
    std::string absent;
    present(&absent);
    if (why) *why = absent.empty() ? "USB camera " + ids_text() + ": cannot open (permissions?)" : absent;
    return false;
  }
  const int r = libusb_reset_device(h);
  libusb_close(h);
  if (r == 0 || r == LIBUSB_ERROR_NOT_FOUND) return true;
  if (why) *why = "USB camera " + ids_text() + ": libusb_reset_device: " + usb_error(r);
  return false;
}

bool UsbCameraLink::hotplug_supported() const { return libusb_has_capability(LIBUSB_CAP_HAS_HOTPLUG) != 0; }

bool UsbCameraLink::watch_hotplug(std::string* why) {
  if (hotplug_registered_) return true;
  if (!hotplug_supported()) {
    if (why) *why = "libusb has no hot-plug support on this platform";
    return false;
  }
  const int r = libusb_hotplug_register_callback(
      ctx_, static_cast<libusb_hotplug_event>(LIBUSB_HOTPLUG_EVENT_DEVICE_ARRIVED | LIBUSB_HOTPLUG_EVENT_DEVICE_LEFT),
      LIBUSB_HOTPLUG_ENUMERATE, vendor_id_, product_id_, LIBUSB_HOTPLUG_MATCH_ANY, on_hotplug, this, &hotplug_handle_);
  if (r != LIBUSB_SUCCESS) {
    if (why) *why = "USB camera " + ids_text() + ": libusb_hotplug_register_callback: " + usb_error(r);
    return false;
  }
  hotplug_registered_ = true;
  return true;
}

void UsbCameraLink::handle_events() {
  timeval zero{0, 0};
  libusb_handle_events_timeout_completed(ctx_, &zero, nullptr);
}

std::vector<int> UsbCameraLink::poll_fds() const {
  std::vector<int> fds;
  const libusb_pollfd** list = libusb_get_pollfds(ctx_);
  if (list == nullptr) return fds;
  for (const libusb_pollfd** p = list; *p != nullptr; ++p) fds.push_back((*p)->fd);
  libusb_free_pollfds(list);
  return fds;
}

}  // namespace armap::camera
