// Groups the lidars' rotations into sweeps: one rotation of the primary lidar (the horizontal one,
// lidars[0]) plus the rotation of every other lidar that overlaps it most.
//
// The two RS-16s spin at the same rate with unrelated phases, so their rotations never line up;
// de-skew moves every point to the sweep's reference time by its own timestamp, so a sweep only
// needs each other-lidar rotation attached to the primary rotation whose middle is nearest to its
// own middle (at most half a rotation away). A primary rotation is released once that choice is
// settled: when another lidar's rotation with a later middle has arrived, or, if that lidar has
// gone quiet, when the next primary rotation arrives (one rotation of latency, 0.1 s). A lidar that
// drops out therefore never stalls the odometry; the sweep just holds fewer lidars and says so.
// If the primary lidar is silent, sweeps are made of the first lidar that still sends.
#pragma once

#include <cstdint>
#include <deque>
#include <vector>

#include "armap/types/scan.hpp"

namespace armap::odometry {

struct Sweep {
  std::vector<Scan> scans;     // primary first, each in its own lidar frame
  TstUs begin_tst_us = 0;      // earliest point
  TstUs end_tst_us = 0;        // latest point
  TstUs reference_tst_us = 0;  // middle of the primary rotation: the instant the sweep's pose is for
  TstUs lead_span_us = 0;      // first to last point of the primary rotation
};

struct SweepAssemblerCounters {
  std::uint64_t sweeps = 0;
  std::uint64_t unmatched_scans = 0;  // a non-primary rotation no primary rotation was near
  std::uint64_t empty_scans = 0;      // rotations without points (ignored)
  std::uint64_t late_scans = 0;       // arrived after their sweep was released
};

class SweepAssembler {
 public:
  SweepAssembler(int lidar_count, TstUs rotation_period_us = 100'000);

  void add(Scan scan);
  // Releases the oldest settled sweep. flush: the input has ended, release everything.
  bool pop(Sweep& out, bool flush = false);

  const SweepAssemblerCounters& counters() const { return counters_; }

 private:
  // A rotation waiting for its sweep, with the time span of its points (computed once on arrival:
  // a rotation holds ~29,000 points and the queue is asked about it on every IMU sample).
  struct Pending {
    Scan scan;
    TstUs begin_tst_us = 0, end_tst_us = 0;
    TstUs middle_tst_us() const { return begin_tst_us + (end_tst_us - begin_tst_us) / 2; }
  };
  static Pending pending_of(Scan scan);
  bool settled(const Pending& primary) const;
  int primary_lidar(bool flush) const;

  int lidar_count_;
  TstUs period_us_;
  std::vector<std::deque<Pending>> pending_;  // per lidar, arrival order
  std::vector<TstUs> last_seen_middle_;       // per lidar, middle of the newest rotation received
  TstUs released_middle_ = 0;
  bool released_any_ = false;
  SweepAssemblerCounters counters_;
};

}  // namespace armap::odometry
