// The camera's USB side through libusb. Skipped where libusb has no USB to look at (containers
// without usbfs); where it has, absence of the rig's camera is reported by ids, and hot-plug
// registration is exercised when libusb supports it.
#include "armap/camera/usb_camera_link.hpp"

#include <gtest/gtest.h>

#include <memory>

namespace armap::camera {
namespace {

constexpr std::uint16_t kVendor = 0x2e1a, kProduct = 0x0002;  // firmware_config/rig.yaml camera

std::unique_ptr<UsbCameraLink> open_or_skip(std::string& skip) {
  try {
    return std::make_unique<UsbCameraLink>(kVendor, kProduct);
  } catch (const UsbError& e) {
    skip = e.what();
    return nullptr;
  }
}

TEST(UsbCameraLink, InitFailureNamesTheCamera) {
  std::string skip;
  const auto link = open_or_skip(skip);
  if (!link) {
    EXPECT_EQ(skip.rfind("USB camera 2e1a:0002: libusb_init: ", 0), 0u) << skip;
    GTEST_SKIP() << "libusb cannot start here: " << skip;
  }
  EXPECT_EQ(link->ids_text(), "2e1a:0002");
}

TEST(UsbCameraLink, AbsentCameraIsReportedByItsIds) {
  std::string skip;
  const auto link = open_or_skip(skip);
  if (!link) GTEST_SKIP() << "libusb cannot start here: " << skip;
  std::string why;
  if (link->present(&why)) GTEST_SKIP() << "the rig's camera is attached; nothing absent to report";
  EXPECT_EQ(why.rfind("USB camera 2e1a:0002 not attached (", 0), 0u) << why;
  std::string reset_why;
  EXPECT_FALSE(link->reset(&reset_why));
  EXPECT_EQ(reset_why.rfind("USB camera 2e1a:0002 not attached", 0), 0u) << reset_why;
}

TEST(UsbCameraLink, ResetsAnAttachedCamera) {
  std::string skip;
  const auto link = open_or_skip(skip);
  if (!link) GTEST_SKIP() << "libusb cannot start here: " << skip;
  std::string why;
  if (!link->present(&why)) GTEST_SKIP() << why;
  EXPECT_TRUE(link->reset(&why)) << why;
}

TEST(UsbCameraLink, HotplugRegistrationWhereSupported) {
  std::string skip;
  const auto link = open_or_skip(skip);
  if (!link) GTEST_SKIP() << "libusb cannot start here: " << skip;
  if (!link->hotplug_supported()) GTEST_SKIP() << "libusb has no hot-plug support on this platform";
  std::string why;
  ASSERT_TRUE(link->watch_hotplug(&why)) << why;
  ASSERT_TRUE(link->watch_hotplug(&why)) << "registering twice is harmless";
  link->handle_events();  // zero timeout: returns at once
  std::string absent;
  // LIBUSB_HOTPLUG_ENUMERATE reports a camera already attached as an arrival.
  EXPECT_EQ(link->arrivals(), link->present(&absent) ? 1u : 0u);
  EXPECT_EQ(link->departures(), 0u);
}

}  // namespace
}  // namespace armap::camera
