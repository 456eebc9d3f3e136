#include "armap/eval/ate.hpp"

#include <numbers>
#include <string>
#include <vector>

namespace armap::eval {

AteResult compute_ate(std::span<const PosePair> pairs, AlignMode align) {
  if (pairs.empty()) throw EvalError("ATE: no pose pairs (nothing associated)");
  if (align != AlignMode::kNone && pairs.size() < 3) {
    throw EvalError(std::string("ATE: ") + align_mode_name(align) + " alignment needs at least 3 pose pairs, got " +
                    std::to_string(pairs.size()));
  }
  AteResult r;
  r.pairs = pairs.size();
  r.alignment = align_pairs(pairs, align);
  std::vector<double> trans_m;
  std::vector<double> rot_deg;
  trans_m.reserve(pairs.size());
  rot_deg.reserve(pairs.size());
  for (const PosePair& p : pairs) {
    const Pose3d est = apply(r.alignment, p.est);
    trans_m.push_back((p.ref.translation() - est.translation()).norm());
    rot_deg.push_back(rotation_angle_between(p.ref.rotation(), est.rotation()) * 180.0 / std::numbers::pi);
  }
  r.translation_m = error_stats(std::move(trans_m));
  r.rotation_deg = error_stats(std::move(rot_deg));
  return r;
}

}  // namespace armap::eval
