# armap_drivers_camera: the capture sequence of rig.md "Capture" (trigger on the time-server bus,
# TS_CAM_FIRED, four lens images) over camera backends: V4L2 stills, the camera's USB side
# (libusb: find, hot-plug, reset), and a capture bundle's camera folder.
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)
armap_library(armap_drivers_camera
  SOURCES
    src/lens_image.cpp
    src/camera_backend.cpp
    src/directory_camera_backend.cpp
    src/capture_sequence.cpp
    src/v4l2_device.cpp
    src/v4l2_camera_backend.cpp
    src/usb_camera_link.cpp
  DEPS armap_core armap_config armap_drivers_timeserver
  PRIVATE_DEPS PkgConfig::LIBUSB)
