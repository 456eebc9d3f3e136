// A serial port (or pseudo-terminal) in raw mode for the MTi-3's UART (rig.md: 115200 8N1, no
// flow control). Transport only: it moves bytes and reports what happened to the line; it never
// interprets them. Non-blocking (VMIN = VTIME = 0): the session polls fd() and reads what is there.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace armap::xsens {

enum class ReadStatus : std::uint8_t {
  kData,        // `bytes` > 0
  kWouldBlock,  // nothing to read now
  kHangup,      // the device went away (EIO / ENXIO / end of file: unplugged, pty master closed)
  kError,       // any other errno
};

struct ReadResult {
  ReadStatus status = ReadStatus::kWouldBlock;
  std::size_t bytes = 0;
  int error = 0;  // errno for kHangup / kError
};

class SerialPort {
 public:
  SerialPort() = default;
  SerialPort(SerialPort&& o) noexcept;
  SerialPort& operator=(SerialPort&& o) noexcept;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  ~SerialPort();

  // Opens `path` (symlinks followed, as udev's /dev/armap-imu is one) read-write, no controlling
  // tty, non-blocking, close-on-exec; takes it exclusively (TIOCEXCL for other openers, flock
  // for other cooperating processes, which also holds against root, who TIOCEXCL does not stop);
  // raw 8N1 at `baud`, no flow control, VMIN = VTIME = 0; and discards bytes queued before now.
  // On failure returns nullopt and sets `error` to "open /dev/x: No such file or directory" etc.
  static std::optional<SerialPort> open(const std::string& path, int baud, std::string& error);

  bool is_open() const { return fd_ >= 0; }
  int fd() const { return fd_; }
  const std::string& path() const { return path_; }

  ReadResult read_some(std::span<std::uint8_t> out);
  // Writes everything, waiting for the line at most `timeout` in total. False on timeout or
  // error (`error` says which).
  bool write_all(std::span<const std::uint8_t> bytes, std::chrono::milliseconds timeout, std::string& error);
  // False when the path no longer exists or now names another device than the one open (a
  // replug that gave the same udev name to a new tty).
  bool path_refers_to_open_device() const;
  void close();

 private:
  int fd_ = -1;
  std::string path_;
  dev_t rdev_ = 0;
};

// B115200 etc.; nullopt for a rate termios cannot set.
std::optional<unsigned> termios_speed(int baud);

}  // namespace armap::xsens
