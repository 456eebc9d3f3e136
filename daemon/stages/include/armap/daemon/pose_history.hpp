// The online poses of the last seconds, for dating a capture: the pad's capture answer carries
// the pose at the shutter's TST, interpolated between the sweeps around it (a capture is taken
// standing still, so the two differ by millimetres).
#pragma once

#include <deque>
#include <optional>

#include "armap/daemon/stage_items.hpp"
#include "armap/types/pose.hpp"

namespace armap::daemon {

class PoseHistory {
 public:
  explicit PoseHistory(TstUs keep_us = 60'000'000) : keep_us_(keep_us) {}
  void add(const PoseItem& pose);
  // The pose at tst_us: interpolated between the poses around it, nullopt when no pose is at or
  // after it yet (wait for the next sweep) or the history does not reach back that far.
  std::optional<Pose3d> at(TstUs tst_us) const;
  std::optional<TstUs> newest_tst_us() const;

 private:
  TstUs keep_us_;
  std::deque<PoseItem> poses_;  // increasing tst
};

}  // namespace armap::daemon
