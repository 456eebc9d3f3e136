// When each record of a bundle goes out: an ABSOLUTE schedule, wall = start + (host_ns - origin) /
// speed, computed from the record's own recorded host time and never from the previous send. A
// late send (a scheduling stall, a CAN receiver that was full) therefore never delays the records
// after it: they are due when they are due, and a late stretch catches up by sending at once
// (research/architecture.md §5: ouster's replay CLI does the same; accumulated sleeps drift).
#pragma once

#include <chrono>
#include <functional>
#include <optional>

#include "armap/replay/replay_speed.hpp"
#include "armap/types/time.hpp"

namespace armap::replay {

using ReplayClock = std::chrono::steady_clock;

class ReplaySchedule {
 public:
  // origin_host_ns: the recorded host time that plays at `start` (the bundle's first record).
  ReplaySchedule(ReplayClock::time_point start, HostNs origin_host_ns, ReplaySpeed speed);

  // start + (host_ns - origin) / speed. A record stamped before the origin is due at start; at max
  // speed every record is due at start (it goes as soon as the loop gets to it).
  ReplayClock::time_point due(HostNs host_ns) const;

  ReplayClock::time_point start() const { return start_; }
  HostNs origin_host_ns() const { return origin_; }
  const ReplaySpeed& speed() const { return speed_; }

 private:
  ReplayClock::time_point start_;
  HostNs origin_;
  ReplaySpeed speed_;
};

// Holds the caller until a due time. `wait_until` may return early (the replayer's wait returns
// when a camera trigger arrives, to answer it at once); the pacer then waits again. It returns
// false to give up (the replay is aborted).
class Pacer {
 public:
  using Now = std::function<ReplayClock::time_point()>;
  using WaitUntil = std::function<bool(ReplayClock::time_point)>;

  Pacer(Now now, WaitUntil wait_until);

  // Returns once now() >= due with the lateness, now() - due (zero when on time); nullopt when
  // wait_until gave up.
  std::optional<ReplayClock::duration> await(ReplayClock::time_point due);

 private:
  Now now_;
  WaitUntil wait_until_;
};

}  // namespace armap::replay
