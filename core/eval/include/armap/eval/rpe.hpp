// Relative errors: KITTI odometry drift over path segments (Geiger et al. 2012, devkit
// evaluate_odometry.cpp) and evo_rpe's error over a fixed time or frame delta. Both compare the
// motion between two instants, so they are invariant to any rigid alignment of the estimate.
#pragma once

#include <cstddef>
#include <span>

#include "armap/eval/error_stats.hpp"
#include "armap/eval/trajectory.hpp"

namespace armap::eval {

// KITTI-style drift: for every start pair i, the first pair j at least segment_m further along the
// reference path; E = (T_ref_i^-1 T_ref_j)^-1 (T_est_i^-1 T_est_j). translation_pct = 100 |t(E)| / d,
// rotation_deg_per_m = angle(E) / d, with d the reference path length from i to j (KITTI divides
// by the nominal segment_m; d exceeds it by less than one sample step, and using d makes a 1 %
// scale error read 1 % on a straight path at any sampling). Paths shorter than segment_m give
// segments = 0 and empty stats. EvalError for segment_m not positive and finite.
struct RpeResult {
  double segment_m = 0;
  ErrorStats translation_pct, rotation_deg_per_m;
  std::size_t segments = 0;
};
RpeResult compute_drift(std::span<const PosePair> pairs, double segment_m);

// evo_rpe with the same E between pair i and pair j: translation_m = |t(E)| (-r trans_part),
// rotation_deg = angle(E) (-r angle_deg). By time: j is the first pair at least delta_s after i,
// skipped when it is more than 2 delta_s after i (a hole in the estimate would otherwise compare
// motion over a longer interval). By frames: j = i + delta_frames (evo's --delta_unit f).
struct RpeDeltaResult {
  ErrorStats translation_m, rotation_deg;
  std::size_t pairs = 0;
};
RpeDeltaResult compute_rpe_delta(std::span<const PosePair> pairs, double delta_s);
RpeDeltaResult compute_rpe_delta_frames(std::span<const PosePair> pairs, std::size_t delta_frames);

}  // namespace armap::eval
