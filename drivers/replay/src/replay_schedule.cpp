#include "armap/replay/replay_schedule.hpp"

#include <cmath>
#include <utility>

namespace armap::replay {

ReplaySchedule::ReplaySchedule(ReplayClock::time_point start, HostNs origin_host_ns, ReplaySpeed speed)
    : start_(start), origin_(origin_host_ns), speed_(speed) {}

ReplayClock::time_point ReplaySchedule::due(HostNs host_ns) const {
  if (speed_.max || host_ns <= origin_) return start_;
  // In double: an hour is 3.6e12 ns, far inside the 2^53 that a double holds to the nanosecond.
  const double wall_ns = static_cast<double>(host_ns - origin_) / speed_.factor;
  return start_ + std::chrono::duration_cast<ReplayClock::duration>(
                      std::chrono::nanoseconds(static_cast<std::int64_t>(std::llround(wall_ns))));
}

Pacer::Pacer(Now now, WaitUntil wait_until) : now_(std::move(now)), wait_until_(std::move(wait_until)) {}

std::optional<ReplayClock::duration> Pacer::await(ReplayClock::time_point due) {
  for (;;) {
    const ReplayClock::time_point now = now_();
    if (now >= due) return now - due;
    if (!wait_until_(due)) return std::nullopt;
  }
}

}  // namespace armap::replay
