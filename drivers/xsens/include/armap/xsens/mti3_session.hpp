// The MTi-3 device session on the rig's serial port: Mti3SessionMachine (the protocol: configure,
// ack/timeout/retry, stream, reopen with backoff) driven over a SerialPort (the fd and termios).
// Unplug/replug is survived: a hangup, a read or write error, or the device path going away
// closes the port, and the machine has it reopened and the device configured again.
//
// Driven by poll, never blocking the caller for longer than one write: either call run_once() in
// a loop on the session's own thread, or put poll_fd() into your own poll() and call on_poll()
// with its revents (and at next_deadline()). Callbacks run on that thread; they are meant to push
// into SPSC rings and return. Timers run on steady_clock; samples are stamped with
// CLOCK_MONOTONIC (the daemon's host time).
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <string>

#include "armap/xsens/mti3_session_machine.hpp"
#include "armap/xsens/serial_port.hpp"

namespace armap::xsens {

class Mti3Session {
 public:
  using Clock = std::chrono::steady_clock;

  Mti3Session(Mti3SessionConfig config, Mti3SessionCallbacks callbacks);

  // Waits at most `max_wait` for input or the next timer, then handles both.
  void run_once(std::chrono::milliseconds max_wait);

  // For an external poll loop: -1 while closed (then only the deadline matters).
  int poll_fd() const { return port_.fd(); }
  Clock::time_point next_deadline() const;
  void on_poll(short revents, Clock::time_point now);

  SessionState state() const { return machine_.state(); }
  const SessionStats& stats() const { return machine_.stats(); }
  const DeviceIdentity& device() const { return machine_.device(); }
  const Mti3SessionConfig& config() const { return machine_.config(); }

 private:
  void open_port(Clock::time_point now);
  void read_available(Clock::time_point now);
  void lose_line(const std::string& why, Clock::time_point now);
  // Writes what the machine wants sent, and closes the port once the machine no longer wants it.
  void sync_port(Clock::time_point now);

  Mti3SessionMachine machine_;
  SerialPort port_;
  // A replug may give the udev name to a new tty before the old one reports a hangup.
  Clock::time_point next_path_check_{};
  std::array<std::uint8_t, 4096> read_buf_{};
};

}  // namespace armap::xsens
