// Decides which repeats of a log line to print: the first line of a key prints, repeats within
// `period` after it are counted, and the first one after the period prints with that count.
// Pure (the caller passes the time), so RateLimitedLogger's rule is tested on a virtual clock.
// Not thread-safe: RateLimitedLogger holds its mutex around it.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>

namespace armap::daemon {

class RepeatSuppressor {
 public:
  using Clock = std::chrono::steady_clock;

  explicit RepeatSuppressor(Clock::duration period) : period_(period) {}

  // nullopt: a repeat of `key` within the period of its last printed line, counted and not to be
  // printed. Otherwise print, and the value is how many repeats were suppressed before it.
  std::optional<std::uint64_t> admit(std::string_view key, Clock::time_point now);

  // Repeats counted for `key` and not yet reported (0 for a key never seen).
  std::uint64_t pending(std::string_view key) const;

 private:
  struct KeyState {
    Clock::time_point last_printed;
    std::uint64_t suppressed = 0;
  };

  Clock::duration period_;
  std::map<std::string, KeyState, std::less<>> keys_;  // std::less<>: look up by string_view
};

}  // namespace armap::daemon
