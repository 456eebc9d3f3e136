#include "armap/daemon/pose_history.hpp"

namespace armap::daemon {

void PoseHistory::add(const PoseItem& pose) {
  if (!poses_.empty() && pose.tst_us <= poses_.back().tst_us) return;
  poses_.push_back(pose);
  while (!poses_.empty() && poses_.back().tst_us - poses_.front().tst_us > keep_us_) poses_.pop_front();
}

std::optional<TstUs> PoseHistory::newest_tst_us() const {
  if (poses_.empty()) return std::nullopt;
  return poses_.back().tst_us;
}

std::optional<Pose3d> PoseHistory::at(TstUs tst_us) const {
  if (poses_.empty() || tst_us > poses_.back().tst_us || tst_us < poses_.front().tst_us) return std::nullopt;
  for (std::size_t i = 1; i < poses_.size(); ++i) {
    const PoseItem& a = poses_[i - 1];
    const PoseItem& b = poses_[i];
    if (tst_us > b.tst_us) continue;
    const double f = static_cast<double>(tst_us - a.tst_us) / static_cast<double>(b.tst_us - a.tst_us);
    return interpolate(Pose3d(a.orientation, a.position), Pose3d(b.orientation, b.position), f);
  }
  return Pose3d(poses_.front().orientation, poses_.front().position);
}

}  // namespace armap::daemon
