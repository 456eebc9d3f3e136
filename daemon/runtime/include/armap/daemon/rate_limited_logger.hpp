// Log lines of a condition that can repeat many times a second (a lidar sending garbage, a ring
// that keeps overflowing): the first line of a key prints, repeats within the period are
// counted, and the next printed line of that key ends "(N repeats suppressed)". For the slow
// threads that report; hot paths count instead of logging (logging.hpp).
#pragma once

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string_view>
#include <utility>

#include "armap/daemon/repeat_suppressor.hpp"

namespace armap::daemon {

class RateLimitedLogger {
 public:
  using Clock = RepeatSuppressor::Clock;

  // logger: where printed lines go (the default logger when null). now: the clock, replaceable
  // for tests.
  explicit RateLimitedLogger(Clock::duration period, std::shared_ptr<spdlog::logger> logger = nullptr,
                             std::function<Clock::time_point()> now = &Clock::now)
      : suppressor_(period), logger_(logger ? std::move(logger) : spdlog::default_logger()), now_(std::move(now)) {}

  // key names the condition ("lidar0.truncated"), not the message: lines of one key with
  // different values are repeats of each other. A line below the logger's level is not counted.
  template <class... Args>
  void log(std::string_view key, spdlog::level::level_enum level, spdlog::format_string_t<Args...> format, Args&&... args) {
    if (!logger_->should_log(level)) return;
    std::optional<std::uint64_t> suppressed;
    {
      const std::lock_guard lock(mutex_);
      suppressed = suppressor_.admit(key, now_());
    }
    if (!suppressed) return;
    if (*suppressed == 0) {
      logger_->log(level, format, std::forward<Args>(args)...);
      return;
    }
    logger_->log(level, "{} ({} {} suppressed)", fmt::format(format, std::forward<Args>(args)...), *suppressed,
                 *suppressed == 1 ? "repeat" : "repeats");
  }

  template <class... Args>
  void warn(std::string_view key, spdlog::format_string_t<Args...> format, Args&&... args) {
    log(key, spdlog::level::warn, format, std::forward<Args>(args)...);
  }
  template <class... Args>
  void error(std::string_view key, spdlog::format_string_t<Args...> format, Args&&... args) {
    log(key, spdlog::level::err, format, std::forward<Args>(args)...);
  }
  template <class... Args>
  void info(std::string_view key, spdlog::format_string_t<Args...> format, Args&&... args) {
    log(key, spdlog::level::info, format, std::forward<Args>(args)...);
  }

 private:
  std::mutex mutex_;
  RepeatSuppressor suppressor_;
  std::shared_ptr<spdlog::logger> logger_;
  std::function<Clock::time_point()> now_;
};

}  // namespace armap::daemon
