#include "armap/eval/rpe.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace armap::eval {

namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;
// Times are TST seconds near 1.8e9, where a double resolves 0.24 us: an interval counts as
// reaching delta_s when it is short of it by less than 1 us (10 Hz stamps k/10 are not exact).
constexpr double kTimeTolS = 1e-6;

// E = (T_ref_i^-1 T_ref_j)^-1 (T_est_i^-1 T_est_j), the error of the estimated motion i -> j.
Pose3d relative_error(const PosePair& i, const PosePair& j) {
  const Pose3d d_ref = i.ref.inverse() * j.ref;
  const Pose3d d_est = i.est.inverse() * j.est;
  return d_ref.inverse() * d_est;
}

double angle_rad(const Pose3d& e) { return so3_log(e.rotation()).norm(); }

struct DeltaErrors {
  std::vector<double> trans_m, rot_deg;
  void add(const Pose3d& e) {
    trans_m.push_back(e.translation().norm());
    rot_deg.push_back(angle_rad(e) * kDegPerRad);
  }
  RpeDeltaResult result() {
    RpeDeltaResult r;
    r.pairs = trans_m.size();
    r.translation_m = error_stats(std::move(trans_m));
    r.rotation_deg = error_stats(std::move(rot_deg));
    return r;
  }
};

}  // namespace

RpeResult compute_drift(std::span<const PosePair> pairs, double segment_m) {
  if (!(segment_m > 0) || !std::isfinite(segment_m)) throw EvalError("drift: segment length must be positive");
  const std::vector<double> dist_m = reference_distance_m(pairs);
  std::vector<double> trans_pct;
  std::vector<double> rot_deg_per_m;
  std::size_t j = 0;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    // dist_m is non-decreasing, so the end index only moves forward.
    j = std::max(j, i + 1);
    while (j < pairs.size() && dist_m[j] - dist_m[i] < segment_m) ++j;
    if (j >= pairs.size()) break;
    const double d_m = dist_m[j] - dist_m[i];
    const Pose3d e = relative_error(pairs[i], pairs[j]);
    trans_pct.push_back(100.0 * e.translation().norm() / d_m);
    rot_deg_per_m.push_back(angle_rad(e) * kDegPerRad / d_m);
  }
  RpeResult r;
  r.segment_m = segment_m;
  r.segments = trans_pct.size();
  r.translation_pct = error_stats(std::move(trans_pct));
  r.rotation_deg_per_m = error_stats(std::move(rot_deg_per_m));
  return r;
}

RpeDeltaResult compute_rpe_delta(std::span<const PosePair> pairs, double delta_s) {
  if (!(delta_s > 0) || !std::isfinite(delta_s)) throw EvalError("RPE: delta must be positive");
  DeltaErrors errors;
  std::size_t j = 0;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    j = std::max(j, i + 1);
    while (j < pairs.size() && pairs[j].t_s - pairs[i].t_s < delta_s - kTimeTolS) ++j;
    if (j >= pairs.size()) break;
    if (pairs[j].t_s - pairs[i].t_s > 2.0 * delta_s) continue;
    errors.add(relative_error(pairs[i], pairs[j]));
  }
  return errors.result();
}

RpeDeltaResult compute_rpe_delta_frames(std::span<const PosePair> pairs, std::size_t delta_frames) {
  if (delta_frames == 0) throw EvalError("RPE: delta must be at least one frame");
  DeltaErrors errors;
  for (std::size_t i = 0; i + delta_frames < pairs.size(); ++i) {
    errors.add(relative_error(pairs[i], pairs[i + delta_frames]));
  }
  return errors.result();
}

}  // namespace armap::eval
