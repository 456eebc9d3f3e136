// One V4L2 capture device delivering stills (linux/videodev2.h): open /dev/videoN, VIDIOC_QUERYCAP
// (video capture + streaming), pick the encoded format (MJPEG unless told otherwise, JPEG as the
// fallback; VIDIOC_ENUM_FMT / VIDIOC_S_FMT), mmap a few buffers (VIDIOC_REQBUFS / QUERYBUF / QBUF)
// and stream (VIDIOC_STREAMON). After a trigger, take_frame_after() dequeues (VIDIOC_DQBUF on a
// non-blocking fd; the caller polls fd()) and keeps the first frame exposed after the trigger,
// requeueing every buffer so the driver never starves.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "armap/types/time.hpp"

namespace armap::camera {

class V4l2Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct V4l2Options {
  std::string path = "/dev/video0";
  std::uint32_t width = 0;  // 0 keeps the driver's current size
  std::uint32_t height = 0;
  std::uint32_t fourcc = 0;  // 0 = V4L2_PIX_FMT_MJPEG
  unsigned buffer_count = 4;
};

// "MJPG" for V4L2_PIX_FMT_MJPEG; non-printable bytes as '.'.
std::string fourcc_to_string(std::uint32_t fourcc);

class V4l2Device {
 public:
  // Throws V4l2Error "PATH: VIDIOC_...: strerror" (or what the device lacks).
  explicit V4l2Device(const V4l2Options& options);
  ~V4l2Device();
  V4l2Device(const V4l2Device&) = delete;
  V4l2Device& operator=(const V4l2Device&) = delete;

  enum class Take : std::uint8_t { kFrame, kNotYet, kError };
  // Non-blocking. Frames stamped before `not_before_mono_ns` (CLOCK_MONOTONIC) are stale and
  // dropped; the first later one is copied into `out` with its stamp. Drivers without monotonic
  // buffer stamps are stamped at dequeue.
  Take take_frame_after(HostNs not_before_mono_ns, std::vector<std::uint8_t>& out, HostNs& stamp_mono_ns,
                        std::string* why);

  int fd() const { return fd_; }
  const std::string& path() const { return path_; }
  const std::string& card() const { return card_; }
  const std::string& bus_info() const { return bus_info_; }
  std::uint32_t fourcc() const { return fourcc_; }
  std::uint32_t width() const { return width_; }
  std::uint32_t height() const { return height_; }

 private:
  void close_all();

  struct Mapping {
    void* start = nullptr;
    std::size_t length = 0;
  };
  std::string path_;
  int fd_ = -1;
  bool streaming_ = false;
  std::vector<Mapping> buffers_;
  std::string card_, bus_info_;
  std::uint32_t fourcc_ = 0, width_ = 0, height_ = 0;
};

}  // namespace armap::camera
