// Absolute trajectory error (Sturm et al. 2012, TUM RGB-D benchmark; evo_ape): after aligning the
// estimate to the reference, the distance between corresponding positions and the angle between
// corresponding orientations.
#pragma once

#include <cstddef>
#include <span>

#include "armap/eval/error_stats.hpp"
#include "armap/eval/trajectory.hpp"
#include "armap/eval/umeyama.hpp"

namespace armap::eval {

struct AteResult {
  ErrorStats translation_m, rotation_deg;
  Alignment alignment;
  std::size_t pairs = 0;
};

// translation_m = |p_ref - p_est'| (evo_ape -r trans_part), rotation_deg = angle(R_ref^T R_est')
// (evo_ape -r angle_deg), with est' = the aligned estimate. EvalError for no pairs, or fewer than
// 3 when aligning (Umeyama's conditions).
AteResult compute_ate(std::span<const PosePair> pairs, AlignMode align = AlignMode::kSE3);

}  // namespace armap::eval
