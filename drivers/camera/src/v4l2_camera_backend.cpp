#include "armap/camera/v4l2_camera_backend.hpp"

#include <cctype>
#include <chrono>
#include <stdexcept>
#include <thread>

namespace armap::camera {

std::vector<V4l2Options> v4l2_lens_options(const config::CameraConfig& camera) {
  const std::string& first = camera.v4l2_device;
  std::size_t digits = first.size();
  while (digits > 0 && std::isdigit(static_cast<unsigned char>(first[digits - 1]))) --digits;
  if (digits == first.size()) {
    throw std::invalid_argument("camera.v4l2_device '" + first + "' does not end in a device number");
  }
  const int base = std::stoi(first.substr(digits));
  std::vector<V4l2Options> out;
  for (std::size_t k = 0; k < camera.lenses.size() && k < static_cast<std::size_t>(kLensCount); ++k) {
    V4l2Options o;
    o.path = first.substr(0, digits) + std::to_string(base + static_cast<int>(k));
    o.width = static_cast<std::uint32_t>(camera.lenses[k].width);
    o.height = static_cast<std::uint32_t>(camera.lenses[k].height);
    out.push_back(o);
  }
  return out;
}

V4l2CameraBackend::V4l2CameraBackend(std::vector<V4l2Options> lenses, UsbCameraLink* usb)
    : options_(std::move(lenses)), usb_(usb) {
  if (options_.size() > static_cast<std::size_t>(kLensCount)) {
    throw std::invalid_argument("V4L2 camera: " + std::to_string(options_.size()) + " lens devices, at most 4");
  }
  open_all();
}

V4l2CameraBackend::~V4l2CameraBackend() = default;

void V4l2CameraBackend::open_all() {
  devices_.clear();
  fds_.clear();
  for (const V4l2Options& o : options_) {
    devices_.push_back(std::make_unique<V4l2Device>(o));
    fds_.push_back(devices_.back()->fd());
  }
}

void V4l2CameraBackend::begin(std::uint32_t capture_id, std::uint8_t lens_mask, HostNs trigger_mono_ns,
                              LensFetch& fetch) {
  fetch = LensFetch{};
  fetch.capture_id = capture_id;
  trigger_mono_ns_ = trigger_mono_ns;
  for (int k = 0; k < kLensCount; ++k) {
    if (((lens_mask >> k) & 1) == 0) continue;
    LensSlot& slot = fetch.lenses[static_cast<std::size_t>(k)];
    if (static_cast<std::size_t>(k) >= devices_.size() || !devices_[static_cast<std::size_t>(k)]) {
      slot.state = LensState::kFailed;
      slot.why = "no V4L2 device for lens " + std::to_string(k);
    } else {
      slot.state = LensState::kPending;
    }
  }
  active_ = true;
}

void V4l2CameraBackend::poll(LensFetch& fetch, HostNs /*now_mono_ns*/) {
  if (!active_) return;
  for (std::size_t k = 0; k < devices_.size(); ++k) {
    LensSlot& slot = fetch.lenses[k];
    if (slot.state != LensState::kPending) continue;
    V4l2Device& dev = *devices_[k];
    std::string why;
    HostNs stamp = 0;
    switch (dev.take_frame_after(trigger_mono_ns_, slot.image.bytes, stamp, &why)) {
      case V4l2Device::Take::kFrame:
        slot.image.format = sniff_image_format(slot.image.bytes);
        slot.image.delivered_mono_ns = stamp;
        if (slot.image.format == ImageFormat::kUnknown) {
          slot.state = LensState::kFailed;
          slot.why = dev.path() + ": frame is not a JPEG (" + fourcc_to_string(dev.fourcc()) + ")";
        } else {
          slot.state = LensState::kDone;
        }
        break;
      case V4l2Device::Take::kNotYet:
        break;
      case V4l2Device::Take::kError:
        slot.state = LensState::kFailed;
        slot.why = why;
        break;
    }
  }
  if (!fetch.pending()) active_ = false;
}

bool V4l2CameraBackend::recover(std::string* why) {
  devices_.clear();
  fds_.clear();
  // Without a USB link, closing and reopening the nodes is all there is to try.
  if (usb_ != nullptr && !usb_->reset(why)) return false;
  // Re-enumeration takes the kernel a moment; recover() is the one call allowed to wait (the
  // daemon runs it when a capture already failed, never in the middle of one).
  std::string last;
  for (int attempt = 0; attempt < 20; ++attempt) {
    try {
      open_all();
      return true;
    } catch (const V4l2Error& e) {
      last = e.what();
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
    }
  }
  if (why) *why = "V4L2 camera did not come back: " + last;
  return false;
}

}  // namespace armap::camera
