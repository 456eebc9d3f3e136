// The three QoS of the daemon's topics (daemon/dds/README.md has the table), each used by the
// writer and the readers of a topic alike so they always match.
//
// Every one pins the data representation to XCDR1: it is what Fast DDS 2.9's generated types
// read (tests/interop), and the types are @final so Cyclone could use it anyway; saying it keeps
// a later change to the types from silently switching the wire format.
#pragma once

#include <cstdint>

#include <dds/dds.h>

namespace armap::daemon::dds {

// A dds_qos_t owned (move-only).
class Qos {
 public:
  Qos();
  ~Qos();
  Qos(Qos&& other) noexcept;
  Qos& operator=(Qos&& other) noexcept;
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;

  const dds_qos_t* get() const { return qos_; }
  dds_qos_t* get() { return qos_; }

 private:
  dds_qos_t* qos_;
};

// Poses: a pad redrawing at 5 Hz takes the sweeps' poses (10 Hz) in batches; 32 is three seconds
// of them, enough for the trajectory across a stall of the pad.
inline constexpr std::int32_t kPoseDepth = 32;
// Previews: one per second or so, each up to 120 kB; the pad wants them all but not a backlog.
inline constexpr std::int32_t kPreviewDepth = 8;
// Commands and results queued unread at most (per reader); a pad sends one at a time.
inline constexpr std::int32_t kCommandQueueLimit = 64;

// State: reliable, transient-local, keep-last 1 (per rig: the topic is keyed). A pad that starts
// late gets the latest state at once, an old one is never worth delivering, and the daemon's
// writer never blocks on a slow pad (keep-last replaces, keep-all would queue).
Qos state_qos();

// Poses and map previews: best-effort, volatile, keep-last `depth`. Only the newest matters and
// a retransmission would arrive after the next sample; a pad on bad WiFi loses samples, never
// slows the daemon. (A lost preview's points are missing from that pad's sketch: acceptable
// for a coverage overview, not for a map.)
Qos stream_qos(std::int32_t depth);

// Commands and results: reliable, volatile, keep-all bounded by kCommandQueueLimit samples.
// Volatile: a daemon that restarts must never act on a command sent to its predecessor.
// Keep-all rather than keep-last: with keep-last N an (N+1)th unread command silently pushes out
// the oldest one, which its pad then waits for in vain; with keep-all bounded by resource limits
// the writer blocks up to max_blocking_time and then dds_write fails, so the pad learns it.
Qos command_qos();

}  // namespace armap::daemon::dds
