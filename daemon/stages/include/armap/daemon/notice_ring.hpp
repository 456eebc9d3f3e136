// Log lines from threads that must not log: a hot thread formats a short notice into a
// preallocated slot (snprintf, no allocation, no lock) and the supervisor thread writes it to the
// log. Only for events (a state change, a refusal), never per packet: per-packet things are
// counters.
#pragma once

#include <array>
#include <cstdarg>
#include <cstdio>

#include "armap/daemon/monitored_ring.hpp"

namespace armap::daemon {

enum class NoticeLevel : std::uint8_t { kDebug, kInfo, kWarning, kError };

struct Notice {
  NoticeLevel level = NoticeLevel::kInfo;
  std::array<char, 240> text;
};

class NoticeRing {
 public:
  explicit NoticeRing(std::size_t capacity = 256) : ring_(capacity) {}

  // Producer (one thread). Lost, and counted, when the supervisor is behind by `capacity` notices.
  __attribute__((format(printf, 3, 4))) void post(NoticeLevel level, const char* format, ...) {
    Notice notice;
    notice.level = level;
    va_list args;
    va_start(args, format);
    std::vsnprintf(notice.text.data(), notice.text.size(), format, args);
    va_end(args);
    ring_.try_push(notice);
  }
  // Consumer (the supervisor).
  Notice* front() noexcept { return ring_.front(); }
  void pop() noexcept { ring_.pop(); }
  std::uint64_t lost() const noexcept { return ring_.counters().snapshot().dropped; }

 private:
  MonitoredRing<Notice> ring_;
};

}  // namespace armap::daemon
