// V4L2 stills: on a machine with capture nodes (a camera, or v4l2loopback) the device is opened,
// its format negotiated and streamed; everywhere, the failures name the device and the step.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cstdlib>
#include <ctime>
#include <filesystem>

#include "armap/config/rig_config.hpp"
#include "armap/camera/v4l2_camera_backend.hpp"

namespace armap::camera {
namespace {

std::vector<std::string> video_nodes() {
  std::vector<std::string> nodes;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/dev", ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("video", 0) == 0) nodes.push_back(e.path().string());
  }
  return nodes;
}

HostNs monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<HostNs>(ts.tv_sec) * kNsPerSecond + ts.tv_nsec;
}

TEST(V4l2Device, MissingNodeNamesPathAndStep) {
  try {
    V4l2Device d({"/dev/video-armap-absent", 0, 0, 0, 4});
    ADD_FAILURE() << "opened a missing node";
  } catch (const V4l2Error& e) {
    EXPECT_EQ(std::string(e.what()), "/dev/video-armap-absent: open: No such file or directory");
  }
}

TEST(V4l2Device, NonVideoNodeFailsAtQueryCap) {
  try {
    V4l2Device d({"/dev/null", 0, 0, 0, 4});
    ADD_FAILURE() << "/dev/null passed for a camera";
  } catch (const V4l2Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/dev/null: VIDIOC_QUERYCAP: ", 0), 0u) << e.what();
  }
}

TEST(V4l2CameraBackend, OpeningNamesTheLensDeviceThatFailed) {
  std::vector<V4l2Options> lenses(2);
  lenses[0].path = "/dev/null";
  lenses[1].path = "/dev/video-armap-absent";
  try {
    V4l2CameraBackend b(lenses);
    ADD_FAILURE() << "opened a camera from /dev/null";
  } catch (const V4l2Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/dev/null: VIDIOC_QUERYCAP", 0), 0u) << e.what();
  }
  EXPECT_THROW(V4l2CameraBackend(std::vector<V4l2Options>(5)), std::invalid_argument);
}

TEST(V4l2Device, FourccNames) {
  EXPECT_EQ(fourcc_to_string(V4L2_PIX_FMT_MJPEG), "MJPG");
  EXPECT_EQ(fourcc_to_string(V4L2_PIX_FMT_YUYV), "YUYV");
  EXPECT_EQ(fourcc_to_string(0x00010203), "....");
}

TEST(V4l2LensOptions, OneNodePerLensAfterTheRigsDevice) {
  const char* src = std::getenv("ARMAP_SOURCE_DIR");
  ASSERT_NE(src, nullptr) << "ARMAP_SOURCE_DIR not set (run through ctest)";
  const config::RigConfig rig = config::load_rig_config(std::string(src) + "/firmware_config/rig.yaml");
  const std::vector<V4l2Options> lenses = v4l2_lens_options(rig.camera);
  ASSERT_EQ(lenses.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(lenses[static_cast<std::size_t>(k)].path, "/dev/video" + std::to_string(k));
    EXPECT_EQ(lenses[static_cast<std::size_t>(k)].width, 2304u);
    EXPECT_EQ(lenses[static_cast<std::size_t>(k)].height, 3840u);
  }
  config::CameraConfig odd = rig.camera;
  odd.v4l2_device = "/dev/v4l/by-id/usb-cam-video-index";
  EXPECT_THROW(v4l2_lens_options(odd), std::invalid_argument);
  odd.v4l2_device = "/dev/video8";
  EXPECT_EQ(v4l2_lens_options(odd)[3].path, "/dev/video11");
}

// Needs a capture node that streams MJPEG or JPEG (a UVC camera, or v4l2loopback fed by a
// producer). Opens it, streams, and takes one frame exposed after "now".
TEST(V4l2Device, StreamsAFrameFromARealNode) {
  const std::vector<std::string> nodes = video_nodes();
  if (nodes.empty()) {
    GTEST_SKIP() << "no /dev/video* on this machine (no V4L2 camera, and no v4l2loopback module in this kernel)";
  }
  std::string tried;
  for (const std::string& node : nodes) {
    try {
      V4l2Device dev({node, 0, 0, 0, 4});
      EXPECT_TRUE(dev.fourcc() == V4L2_PIX_FMT_MJPEG || dev.fourcc() == V4L2_PIX_FMT_JPEG);
      const HostNs after = monotonic_ns();
      std::vector<std::uint8_t> bytes;
      HostNs stamp = 0;
      std::string why;
      for (int i = 0; i < 50; ++i) {
        pollfd p{dev.fd(), POLLIN, 0};
        ::poll(&p, 1, 100);
        const auto t = dev.take_frame_after(after, bytes, stamp, &why);
        ASSERT_NE(t, V4l2Device::Take::kError) << why;
        if (t == V4l2Device::Take::kFrame) break;
      }
      ASSERT_FALSE(bytes.empty()) << node << " (" << dev.card() << ") delivered no frame in 5 s";
      EXPECT_GE(stamp, after);
      EXPECT_EQ(sniff_image_format(bytes), ImageFormat::kJpeg);
      return;
    } catch (const V4l2Error& e) {
      tried += std::string(e.what()) + "; ";
    }
  }
  GTEST_SKIP() << "no node streams MJPEG/JPEG: " << tried;
}

}  // namespace
}  // namespace armap::camera
