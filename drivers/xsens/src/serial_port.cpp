#include "armap/xsens/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace armap::xsens {

namespace {
std::string errno_text(const std::string& what, const std::string& path, int err) {
  return what + " " + path + ": " + std::strerror(err);
}
}  // namespace

std::optional<unsigned> termios_speed(int baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 921600:
      return B921600;
    case 2000000:
      return B2000000;
    case 4000000:
      return B4000000;
    default:
      return std::nullopt;
  }
}

SerialPort::SerialPort(SerialPort&& o) noexcept
    : fd_(std::exchange(o.fd_, -1)), path_(std::move(o.path_)), rdev_(o.rdev_) {}

SerialPort& SerialPort::operator=(SerialPort&& o) noexcept {
  if (this != &o) {
    close();
    fd_ = std::exchange(o.fd_, -1);
    path_ = std::move(o.path_);
    rdev_ = o.rdev_;
  }
  return *this;
}

SerialPort::~SerialPort() { close(); }

void SerialPort::close() {
  if (fd_ >= 0) ::close(fd_);  // also drops the flock
  fd_ = -1;
}

std::optional<SerialPort> SerialPort::open(const std::string& path, int baud, std::string& error) {
  const auto speed = termios_speed(baud);
  if (!speed) {
    error = "open " + path + ": baud rate " + std::to_string(baud) + " is not one termios can set";
    return std::nullopt;
  }
  SerialPort port;
  port.path_ = path;
  port.fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (port.fd_ < 0) {
    error = errno_text("open", path, errno);
    return std::nullopt;
  }
  if (::isatty(port.fd_) == 0) {
    error = errno_text("open (not a tty?)", path, errno);
    return std::nullopt;
  }
  if (::flock(port.fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    error = err == EWOULDBLOCK ? "open " + path + ": already in use (another process holds its lock)"
                               : errno_text("flock", path, err);
    return std::nullopt;
  }
  if (::ioctl(port.fd_, TIOCEXCL) != 0) {
    error = errno_text("ioctl TIOCEXCL", path, errno);
    return std::nullopt;
  }
  termios tio{};
  if (::tcgetattr(port.fd_, &tio) != 0) {
    error = errno_text("tcgetattr (not a tty?)", path, errno);
    return std::nullopt;
  }
  ::cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS | CSIZE);
  tio.c_cflag |= CS8;
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  tio.c_cc[VMIN] = 0;  // reads return what is there; poll() does the waiting
  tio.c_cc[VTIME] = 0;
  ::cfsetispeed(&tio, *speed);
  ::cfsetospeed(&tio, *speed);
  if (::tcsetattr(port.fd_, TCSANOW, &tio) != 0) {
    error = errno_text("tcsetattr", path, errno);
    return std::nullopt;
  }
  ::tcflush(port.fd_, TCIOFLUSH);  // bytes from before we opened belong to nobody
  struct stat st {};
  if (::fstat(port.fd_, &st) == 0) port.rdev_ = st.st_rdev;
  return port;
}

ReadResult SerialPort::read_some(std::span<std::uint8_t> out) {
  ReadResult r;
  if (fd_ < 0) {
    r.status = ReadStatus::kHangup;
    r.error = EBADF;
    return r;
  }
  for (;;) {
    const ssize_t n = ::read(fd_, out.data(), out.size());
    if (n > 0) {
      r.status = ReadStatus::kData;
      r.bytes = static_cast<std::size_t>(n);
      return r;
    }
    if (n == 0) {
      // VMIN = 0 gives 0 both for "nothing yet" and for a hung-up line; poll tells them apart.
      pollfd p{fd_, POLLIN, 0};
      const bool hung_up = ::poll(&p, 1, 0) > 0 && (p.revents & (POLLHUP | POLLERR | POLLNVAL)) != 0;
      r.status = hung_up ? ReadStatus::kHangup : ReadStatus::kWouldBlock;
      r.error = hung_up ? EIO : 0;
      return r;
    }
    if (errno == EINTR) continue;
    r.error = errno;
    if (errno == EAGAIN || errno == EWOULDBLOCK) {
      r.status = ReadStatus::kWouldBlock;
    } else if (errno == EIO || errno == ENXIO || errno == ENODEV) {
      r.status = ReadStatus::kHangup;
    } else {
      r.status = ReadStatus::kError;
    }
    return r;
  }
}

bool SerialPort::write_all(std::span<const std::uint8_t> bytes, std::chrono::milliseconds timeout, std::string& error) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) {
      error = errno_text("write", path_, errno);
      return false;
    }
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      error = "write " + path_ + ": line busy, " + std::to_string(bytes.size() - done) + " bytes not sent in time";
      return false;
    }
    pollfd p{fd_, POLLOUT, 0};
    ::poll(&p, 1, static_cast<int>(left.count()));
  }
  return true;
}

bool SerialPort::path_refers_to_open_device() const {
  struct stat st {};
  if (::stat(path_.c_str(), &st) != 0) return false;
  return st.st_rdev == rdev_;
}

}  // namespace armap::xsens
