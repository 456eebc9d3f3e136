// Loop-closure candidates (paper IV-C): pairs of submaps that are near in space and far apart in
// the walk. "Far apart" is both time and path: standing still for a minute is not a revisit, and a
// slow lap of a small room is one. Candidates are only candidates: the registration and its
// verification decide (issue 10).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "armap/submap/submap.hpp"

namespace armap::submap {

struct LoopCandidateParams {
  double max_distance_m = 5.0;    // between the submaps' poses: two submaps of a 3 m walk this far apart still overlap
  double min_separation_s = 30.0;
  double min_path_separation_m = 10.0;  // walked between them
};

struct LoopCandidate {
  std::size_t newer = 0, older = 0;  // Submap::index
  double distance_m = 0;
};

// Every pair (newer, older) that qualifies, ordered by newer then older. O(n^2) over the submaps'
// poses: 600 submaps (a 30 minute walk) are 180,000 distance checks. std::invalid_argument for
// non-positive or non-finite parameters.
std::vector<LoopCandidate> find_loop_candidates(std::span<const Submap> submaps, const LoopCandidateParams& params = {});

// The candidates whose newer submap is submaps[newer], against every earlier one, ordered by older:
// what find_loop_candidates gives for it, so a caller can verify each submap's candidates as soon
// as it is built (the pairs depend on the two submaps only).
std::vector<LoopCandidate> loop_candidates_of(std::span<const Submap> submaps, std::size_t newer,
                                              const LoopCandidateParams& params = {});

}  // namespace armap::submap
