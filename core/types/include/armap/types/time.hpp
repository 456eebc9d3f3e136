// Time bases of the rig (rig.md "Frames and units").
//
// TST: time-server time, integer microseconds since the Unix epoch. Every sample that leaves the
// drivers carries it. Host time: the host's clocks in integer nanoseconds, kept beside TST for
// latency and diagnostics (CLOCK_REALTIME in bundle files, CLOCK_MONOTONIC inside the daemon).
// Plain integer aliases with the unit in every variable name (`tst_us`, `host_ns`) keep arithmetic
// readable; conversions are spelled out below so no unit is ever guessed.
#pragma once

#include <cstdint>
#include <string>

namespace armap {

using TstUs = std::int64_t;   // time-server time, µs since the Unix epoch
using HostNs = std::int64_t;  // host clock, ns (realtime in files, monotonic in the daemon)

inline constexpr std::int64_t kUsPerSecond = 1'000'000;
inline constexpr std::int64_t kNsPerSecond = 1'000'000'000;

constexpr double tst_to_seconds(TstUs tst_us) { return static_cast<double>(tst_us) * 1e-6; }
constexpr double host_to_seconds(HostNs host_ns) { return static_cast<double>(host_ns) * 1e-9; }

// Rounds to the nearest microsecond (halves away from zero).
TstUs seconds_to_tst(double seconds);
HostNs seconds_to_host(double seconds);

// Broken-down UTC time; `timegm`, never local time (rs_driver issue #29 shows what mktime does).
struct UtcDateTime {
  int year = 1970;  // full year
  int month = 1;    // 1..12
  int day = 1;      // 1..31
  int hour = 0;
  int minute = 0;
  int second = 0;
  int microsecond = 0;  // 0..999999
};

UtcDateTime utc_from_tst(TstUs tst_us);
TstUs tst_from_utc(const UtcDateTime& utc);

// ISO 8601 with microseconds and a Z, e.g. "2026-05-12T09:30:00.000125Z".
std::string format_iso8601(TstUs tst_us);

}  // namespace armap
