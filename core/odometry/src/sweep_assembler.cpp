#include "armap/odometry/sweep_assembler.hpp"

#include <algorithm>
#include <cstdlib>
#include <limits>

namespace armap::odometry {

SweepAssembler::SweepAssembler(int lidar_count, TstUs rotation_period_us)
    : lidar_count_(std::max(lidar_count, 1)),
      period_us_(rotation_period_us),
      pending_(static_cast<std::size_t>(lidar_count_)),
      last_seen_middle_(static_cast<std::size_t>(lidar_count_), std::numeric_limits<TstUs>::min()) {}

SweepAssembler::Pending SweepAssembler::pending_of(Scan scan) {
  std::int32_t lo = std::numeric_limits<std::int32_t>::max(), hi = std::numeric_limits<std::int32_t>::min();
  for (const LidarPoint& p : scan.points) {
    lo = std::min(lo, p.dt_ns);
    hi = std::max(hi, p.dt_ns);
  }
  Pending out;
  out.begin_tst_us = scan.stamp_tst_us + lo / 1000;
  out.end_tst_us = scan.stamp_tst_us + (hi + 999) / 1000;
  out.scan = std::move(scan);
  return out;
}

void SweepAssembler::add(Scan scan) {
  if (scan.lidar_id >= lidar_count_) {
    ++counters_.unmatched_scans;
    return;
  }
  if (scan.points.empty()) {
    ++counters_.empty_scans;
    return;
  }
  const auto id = static_cast<std::size_t>(scan.lidar_id);
  Pending pending = pending_of(std::move(scan));
  const TstUs middle = pending.middle_tst_us();
  last_seen_middle_[id] = std::max(last_seen_middle_[id], middle);
  if (released_any_ && middle <= released_middle_ - period_us_ / 2) {
    ++counters_.late_scans;
    return;
  }
  pending_[id].push_back(std::move(pending));
}

int SweepAssembler::primary_lidar(bool flush) const {
  // The lowest-numbered lidar leads; another one takes over only while every lower one has been
  // silent for three rotations (a dropout), never because of a momentary empty queue.
  for (int id = 0; id < lidar_count_; ++id) {
    const auto index = static_cast<std::size_t>(id);
    if (!pending_[index].empty()) return id;
    bool silent = flush;
    for (int other = id + 1; other < lidar_count_ && !silent; ++other) {
      silent = last_seen_middle_[static_cast<std::size_t>(other)] > last_seen_middle_[index] + 3 * period_us_;
    }
    if (!silent) return -1;
  }
  return -1;
}

bool SweepAssembler::settled(const Pending& primary) const {
  const TstUs middle = primary.middle_tst_us();
  const int primary_id = primary.scan.lidar_id;
  for (int id = 0; id < lidar_count_; ++id) {
    if (id == primary_id) continue;
    // Settled for this lidar once it sent a rotation whose middle is past ours, or has been silent
    // for a whole rotation beyond it (the primary's next rotation proves that time has passed).
    if (last_seen_middle_[static_cast<std::size_t>(id)] >= middle) continue;
    const auto& own = pending_[static_cast<std::size_t>(primary_id)];
    if (own.size() >= 2 && own[1].middle_tst_us() >= middle + period_us_ / 2) continue;
    return false;
  }
  return true;
}

bool SweepAssembler::pop(Sweep& out, bool flush) {
  const int primary = primary_lidar(flush);
  if (primary < 0) return false;
  auto& own = pending_[static_cast<std::size_t>(primary)];
  if (!flush && !settled(own.front())) return false;

  Pending& head = own.front();
  const TstUs middle = head.middle_tst_us();
  out.scans.clear();
  out.begin_tst_us = head.begin_tst_us;
  out.end_tst_us = head.end_tst_us;
  out.lead_span_us = head.end_tst_us - head.begin_tst_us;
  out.scans.push_back(std::move(head.scan));
  own.pop_front();

  for (int id = 0; id < lidar_count_; ++id) {
    if (id == primary) continue;
    auto& queue = pending_[static_cast<std::size_t>(id)];
    // Rotations that belong to no primary rotation (their middle is more than half a period
    // before ours) are dropped; then the nearest one within half a period is attached.
    while (!queue.empty() && queue.front().middle_tst_us() < middle - period_us_ / 2) {
      queue.pop_front();
      ++counters_.unmatched_scans;
    }
    if (!queue.empty() && std::llabs(queue.front().middle_tst_us() - middle) <= period_us_ / 2) {
      out.begin_tst_us = std::min(out.begin_tst_us, queue.front().begin_tst_us);
      out.end_tst_us = std::max(out.end_tst_us, queue.front().end_tst_us);
      out.scans.push_back(std::move(queue.front().scan));
      queue.pop_front();
    }
  }

  out.reference_tst_us = middle;
  released_middle_ = middle;
  released_any_ = true;
  ++counters_.sweeps;
  return true;
}

}  // namespace armap::odometry
