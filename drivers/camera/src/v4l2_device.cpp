#include "armap/camera/v4l2_device.hpp"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

namespace armap::camera {
namespace {

int xioctl(int fd, unsigned long request, void* arg) {
  int r;
  do {
    r = ::ioctl(fd, request, arg);
  } while (r < 0 && errno == EINTR);
  return r;
}

HostNs monotonic_now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<HostNs>(ts.tv_sec) * kNsPerSecond + ts.tv_nsec;
}

std::string cstr(const std::uint8_t* bytes, std::size_t max) {
  std::size_t n = 0;
  while (n < max && bytes[n] != 0) ++n;
  return std::string(reinterpret_cast<const char*>(bytes), n);
}

}  // namespace

std::string fourcc_to_string(std::uint32_t fourcc) {
  std::string s(4, '.');
  for (int i = 0; i < 4; ++i) {
    const char c = static_cast<char>((fourcc >> (8 * i)) & 0xFF);
    if (c >= 32 && c < 127) s[static_cast<std::size_t>(i)] = c;
  }
  return s;
}

V4l2Device::V4l2Device(const V4l2Options& options) : path_(options.path) {
  auto fail = [&](const std::string& what, int e) {
    close_all();
    throw V4l2Error(path_ + ": " + what + (e != 0 ? std::string(": ") + std::strerror(e) : std::string()));
  };
  fd_ = ::open(path_.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) fail("open", errno);

  v4l2_capability cap{};
  if (xioctl(fd_, VIDIOC_QUERYCAP, &cap) < 0) fail("VIDIOC_QUERYCAP", errno);
  card_ = cstr(cap.card, sizeof cap.card);
  bus_info_ = cstr(cap.bus_info, sizeof cap.bus_info);
  // device_caps describes this node; capabilities the whole physical device.
  const std::uint32_t caps = (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
  if ((caps & V4L2_CAP_VIDEO_CAPTURE) == 0) fail("not a video capture device (" + card_ + ")", 0);
  if ((caps & V4L2_CAP_STREAMING) == 0) fail("no streaming I/O (mmap buffers) on " + card_, 0);

  const std::uint32_t wanted = options.fourcc != 0 ? options.fourcc : V4L2_PIX_FMT_MJPEG;
  std::uint32_t chosen = 0;
  std::string offered;
  for (std::uint32_t index = 0;; ++index) {
    v4l2_fmtdesc desc{};
    desc.index = index;
    desc.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (xioctl(fd_, VIDIOC_ENUM_FMT, &desc) < 0) break;  // EINVAL ends the list
    offered += (offered.empty() ? "" : ", ") + fourcc_to_string(desc.pixelformat);
    if (desc.pixelformat == wanted) chosen = wanted;
    if (chosen == 0 && desc.pixelformat == V4L2_PIX_FMT_JPEG) chosen = V4L2_PIX_FMT_JPEG;
  }
  if (chosen == 0) {
    fail("offers neither " + fourcc_to_string(wanted) +
             " nor JPEG (offers: " + (offered.empty() ? "nothing" : offered) + ")",
         0);
  }

  v4l2_format fmt{};
  fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (xioctl(fd_, VIDIOC_G_FMT, &fmt) < 0) fail("VIDIOC_G_FMT", errno);
  fmt.fmt.pix.pixelformat = chosen;
  if (options.width != 0) fmt.fmt.pix.width = options.width;
  if (options.height != 0) fmt.fmt.pix.height = options.height;
  fmt.fmt.pix.field = V4L2_FIELD_NONE;
  if (xioctl(fd_, VIDIOC_S_FMT, &fmt) < 0) fail("VIDIOC_S_FMT " + fourcc_to_string(chosen), errno);
  if (fmt.fmt.pix.pixelformat != chosen) {
    fail("VIDIOC_S_FMT gave " + fourcc_to_string(fmt.fmt.pix.pixelformat) + " for " + fourcc_to_string(chosen), 0);
  }
  fourcc_ = chosen;
  width_ = fmt.fmt.pix.width;
  height_ = fmt.fmt.pix.height;

  v4l2_requestbuffers req{};
  req.count = options.buffer_count == 0 ? 4 : options.buffer_count;
  req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  req.memory = V4L2_MEMORY_MMAP;
  if (xioctl(fd_, VIDIOC_REQBUFS, &req) < 0) fail("VIDIOC_REQBUFS", errno);
  if (req.count == 0) fail("VIDIOC_REQBUFS granted no buffers", 0);
  for (std::uint32_t i = 0; i < req.count; ++i) {
    v4l2_buffer buf{};
    buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buf.memory = V4L2_MEMORY_MMAP;
    buf.index = i;
    if (xioctl(fd_, VIDIOC_QUERYBUF, &buf) < 0) fail("VIDIOC_QUERYBUF", errno);
    void* start = ::mmap(nullptr, buf.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, buf.m.offset);
    if (start == MAP_FAILED) fail("mmap buffer " + std::to_string(i), errno);
    buffers_.push_back({start, buf.length});
    if (xioctl(fd_, VIDIOC_QBUF, &buf) < 0) fail("VIDIOC_QBUF", errno);
  }
  int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (xioctl(fd_, VIDIOC_STREAMON, &type) < 0) fail("VIDIOC_STREAMON", errno);
  streaming_ = true;
}

V4l2Device::~V4l2Device() { close_all(); }

void V4l2Device::close_all() {
  if (streaming_) {
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    (void)xioctl(fd_, VIDIOC_STREAMOFF, &type);
    streaming_ = false;
  }
  for (const Mapping& m : buffers_) ::munmap(m.start, m.length);
  buffers_.clear();
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

V4l2Device::Take V4l2Device::take_frame_after(HostNs not_before_mono_ns, std::vector<std::uint8_t>& out,
                                              HostNs& stamp_mono_ns, std::string* why) {
  // At most one pass over the buffers: bounded work per call.
  for (std::size_t pass = 0; pass < buffers_.size(); ++pass) {
    v4l2_buffer buf{};
    buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buf.memory = V4L2_MEMORY_MMAP;
    if (xioctl(fd_, VIDIOC_DQBUF, &buf) < 0) {
      if (errno == EAGAIN) return Take::kNotYet;
      if (why) *why = path_ + ": VIDIOC_DQBUF: " + std::strerror(errno);
      return Take::kError;
    }
    HostNs stamp = monotonic_now_ns();
    if ((buf.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC) {
      stamp =
          static_cast<HostNs>(buf.timestamp.tv_sec) * kNsPerSecond + static_cast<HostNs>(buf.timestamp.tv_usec) * 1000;
    }
    const bool fresh = stamp >= not_before_mono_ns && (buf.flags & V4L2_BUF_FLAG_ERROR) == 0 &&
                       buf.index < buffers_.size() && buf.bytesused > 0;
    if (fresh) {
      const Mapping& m = buffers_[buf.index];
      const std::size_t n = std::min<std::size_t>(buf.bytesused, m.length);
      out.assign(static_cast<const std::uint8_t*>(m.start), static_cast<const std::uint8_t*>(m.start) + n);
      stamp_mono_ns = stamp;
    }
    if (xioctl(fd_, VIDIOC_QBUF, &buf) < 0) {
      if (why) *why = path_ + ": VIDIOC_QBUF: " + std::strerror(errno);
      return Take::kError;
    }
    if (fresh) return Take::kFrame;
  }
  return Take::kNotYet;
}

}  // namespace armap::camera
