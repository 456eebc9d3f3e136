#include "armap/xsens/mti3_session.hpp"

#include <poll.h>
#include <time.h>

#include <algorithm>
#include <cstring>

namespace armap::xsens {

namespace {

// The daemon's host time (core/types time.hpp): CLOCK_MONOTONIC.
HostNs monotonic_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<HostNs>(ts.tv_sec) * kNsPerSecond + ts.tv_nsec;
}

// A request and its answer take < 15 ms at 115200 bit/s; a line that takes this long is stuck.
constexpr std::chrono::milliseconds kWriteTimeout{100};

}  // namespace

Mti3Session::Mti3Session(Mti3SessionConfig config, Mti3SessionCallbacks callbacks)
    : machine_(std::move(config), std::move(callbacks), Clock::now()) {}

void Mti3Session::run_once(std::chrono::milliseconds max_wait) {
  const auto now = Clock::now();
  auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(next_deadline() - now);
  wait = std::clamp(wait + std::chrono::milliseconds(1), std::chrono::milliseconds(0), max_wait);
  short revents = 0;
  if (port_.is_open()) {
    pollfd p{port_.fd(), POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(wait.count())) > 0) revents = p.revents;
  } else {
    ::poll(nullptr, 0, static_cast<int>(wait.count()));
  }
  on_poll(revents, Clock::now());
}

Mti3Session::Clock::time_point Mti3Session::next_deadline() const {
  if (!port_.is_open()) return machine_.reopen_at();
  return std::min(machine_.next_deadline(), next_path_check_);
}

void Mti3Session::on_poll(short revents, Clock::time_point now) {
  if (!port_.is_open()) {
    if (now >= machine_.reopen_at()) open_port(now);
    return;
  }
  if ((revents & (POLLIN | POLLHUP | POLLERR | POLLNVAL)) != 0) read_available(now);
  if (port_.is_open() && (revents & (POLLHUP | POLLERR | POLLNVAL)) != 0) {
    lose_line("line hung up (POLLHUP/POLLERR): device unplugged?", now);
  }
  if (!port_.is_open()) return;
  machine_.on_tick(now);
  sync_port(now);
  if (port_.is_open() && now >= next_path_check_) {
    next_path_check_ = now + machine_.config().path_check_period;
    if (!port_.path_refers_to_open_device()) {
      lose_line(machine_.config().device_path + " is gone or names another device", now);
    }
  }
}

void Mti3Session::open_port(Clock::time_point now) {
  std::string error;
  auto port = SerialPort::open(machine_.config().device_path, machine_.config().baud, error);
  if (!port) {
    machine_.on_open_failed(error, now);
    return;
  }
  port_ = std::move(*port);
  next_path_check_ = now + machine_.config().path_check_period;
  machine_.on_opened(now);
  sync_port(now);
}

void Mti3Session::read_available(Clock::time_point now) {
  // Bounded so one chatty device cannot starve the timers.
  for (int i = 0; i < 64 && port_.is_open(); ++i) {
    const ReadResult r = port_.read_some(read_buf_);
    if (r.status == ReadStatus::kData) {
      machine_.on_bytes(std::span<const std::uint8_t>(read_buf_.data(), r.bytes), now, monotonic_ns());
      sync_port(now);
      continue;
    }
    if (r.status == ReadStatus::kHangup) {
      lose_line(std::string("read: ") + std::strerror(r.error) + " (device unplugged?)", now);
    } else if (r.status == ReadStatus::kError) {
      lose_line(std::string("read: ") + std::strerror(r.error), now);
    }
    return;
  }
}

void Mti3Session::lose_line(const std::string& why, Clock::time_point now) {
  machine_.on_line_lost(why, now);
  sync_port(now);
}

void Mti3Session::sync_port(Clock::time_point now) {
  if (port_.is_open() && !machine_.output().empty()) {
    std::string error;
    const bool sent = port_.write_all(machine_.output(), kWriteTimeout, error);
    machine_.clear_output();
    if (!sent) machine_.on_line_lost(error, now);
  }
  if (machine_.state() == SessionState::kClosed) port_.close();
}

}  // namespace armap::xsens
