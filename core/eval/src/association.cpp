#include "armap/eval/association.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace armap::eval {

namespace {

void check_increasing(std::span<const StampedPose> poses, const char* name) {
  for (std::size_t k = 0; k < poses.size(); ++k) {
    if (!std::isfinite(poses[k].t_s)) {
      throw EvalError(std::string("associate: ") + name + " pose " + std::to_string(k) + " has a non-finite time");
    }
    if (k > 0 && !(poses[k].t_s > poses[k - 1].t_s)) {
      char buf[200];
      std::snprintf(buf, sizeof(buf), "associate: %s pose %zu (t=%.9f s) is not later than pose %zu (t=%.9f s)", name,
                    k, poses[k].t_s, k - 1, poses[k - 1].t_s);
      throw EvalError(buf);
    }
  }
}

}  // namespace

std::vector<PosePair> associate(std::span<const StampedPose> est, std::span<const StampedPose> ref, double max_gap_s) {
  if (!(max_gap_s > 0) || !std::isfinite(max_gap_s)) throw EvalError("associate: max_gap_s must be positive");
  check_increasing(est, "estimate");
  check_increasing(ref, "reference");
  std::vector<PosePair> pairs;
  if (ref.empty()) return pairs;
  pairs.reserve(est.size());
  const auto later = [](double t, const StampedPose& p) { return t < p.t_s; };
  for (const StampedPose& e : est) {
    // First reference sample strictly after e.t_s; the one before it is at or before e.t_s.
    const auto after = std::upper_bound(ref.begin(), ref.end(), e.t_s, later);
    if (after == ref.begin()) continue;
    const StampedPose& a = *(after - 1);
    if (a.t_s == e.t_s) {
      pairs.push_back({e.t_s, e.pose, a.pose});
      continue;
    }
    if (after == ref.end()) continue;
    const StampedPose& b = *after;
    if (e.t_s - a.t_s > max_gap_s || b.t_s - e.t_s > max_gap_s) continue;
    const double s = (e.t_s - a.t_s) / (b.t_s - a.t_s);
    pairs.push_back({e.t_s, e.pose, interpolate(a.pose, b.pose, s)});
  }
  return pairs;
}

}  // namespace armap::eval
