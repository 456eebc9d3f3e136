#include "armap/submap/loop_candidates.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace armap::submap {

namespace {

void validate(const LoopCandidateParams& params) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(params.max_distance_m) || !(std::isfinite(params.min_separation_s) && params.min_separation_s >= 0) ||
      !(std::isfinite(params.min_path_separation_m) && params.min_path_separation_m >= 0)) {
    throw std::invalid_argument("LoopCandidateParams: max_distance_m > 0, separations >= 0, all finite");
  }
}

void append_candidates_of(std::span<const Submap> submaps, std::size_t i, const LoopCandidateParams& params,
                          std::vector<LoopCandidate>& out) {
  const Submap& a = submaps[i];
  for (std::size_t j = 0; j < i; ++j) {
    const Submap& b = submaps[j];
    if (tst_to_seconds(a.stamp_tst_us - b.stamp_tst_us) < params.min_separation_s) continue;
    if (a.path_m - b.path_m < params.min_path_separation_m) continue;
    const double d = (a.T_map_submap.translation() - b.T_map_submap.translation()).norm();
    if (d <= params.max_distance_m) out.push_back({a.index, b.index, d});
  }
}

}  // namespace

std::vector<LoopCandidate> find_loop_candidates(std::span<const Submap> submaps, const LoopCandidateParams& params) {
  validate(params);
  std::vector<LoopCandidate> out;
  for (std::size_t i = 0; i < submaps.size(); ++i) append_candidates_of(submaps, i, params, out);
  return out;
}

std::vector<LoopCandidate> loop_candidates_of(std::span<const Submap> submaps, std::size_t newer,
                                              const LoopCandidateParams& params) {
  validate(params);
  if (newer >= submaps.size()) {
    throw std::invalid_argument("loop_candidates_of: submap " + std::to_string(newer) + " of " +
                                std::to_string(submaps.size()));
  }
  std::vector<LoopCandidate> out;
  append_candidates_of(submaps, newer, params, out);
  return out;
}

}  // namespace armap::submap
