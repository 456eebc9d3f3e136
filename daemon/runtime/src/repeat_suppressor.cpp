#include "armap/daemon/repeat_suppressor.hpp"

namespace armap::daemon {

std::optional<std::uint64_t> RepeatSuppressor::admit(std::string_view key, Clock::time_point now) {
  const auto found = keys_.find(key);
  if (found == keys_.end()) {
    keys_.emplace(std::string(key), KeyState{now, 0});
    return 0;
  }
  KeyState& state = found->second;
  if (now - state.last_printed < period_) {
    ++state.suppressed;
    return std::nullopt;
  }
  const std::uint64_t suppressed = state.suppressed;
  state = KeyState{now, 0};
  return suppressed;
}

std::uint64_t RepeatSuppressor::pending(std::string_view key) const {
  const auto found = keys_.find(key);
  return found == keys_.end() ? 0 : found->second.suppressed;
}

}  // namespace armap::daemon
