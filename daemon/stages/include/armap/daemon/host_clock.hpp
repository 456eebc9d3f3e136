// The host clocks the daemon reads: CLOCK_REALTIME for everything that is compared with kernel
// receive stamps (SO_TIMESTAMPNS: lidar datagrams, CAN frames) and goes into the bundle;
// CLOCK_MONOTONIC for timeouts (drivers/camera's capture sequence). vDSO calls, no allocation.
#pragma once

#include <time.h>

#include "armap/types/time.hpp"

namespace armap::daemon {

inline HostNs clock_ns(clockid_t id) noexcept {
  timespec ts{};
  ::clock_gettime(id, &ts);
  return static_cast<HostNs>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}
inline HostNs realtime_ns() noexcept { return clock_ns(CLOCK_REALTIME); }
inline HostNs monotonic_ns() noexcept { return clock_ns(CLOCK_MONOTONIC); }

}  // namespace armap::daemon
