// Pairwise consistency between accepted loops (Mangelson et al., "Pairwise Consistent Measurement
// Set Maximization", ICRA 2018): two loops i (older a_i, newer b_i, measured Z_i = T_ai_bi) and j,
// with the odometry between their ends, form a cycle
//   C_ij = Z_i * O(b_i, b_j) * Z_j^-1 * O(a_j, a_i),   O(x, y) = T_map_x^-1 * T_map_y (odometry),
// which is the identity when both loops are right. Its error may be as large as the odometry can
// drift over the two odometry stretches of the cycle (|path(b_i) - path(b_j)| +
// |path(a_i) - path(a_j)|): that stretch is short for loops close together on the walk, so the
// check stays sharp on a long walk where each loop's own odometry check (drift_model.hpp) has
// grown loose. The largest set of mutually consistent loops is kept (a maximum clique of the
// consistency graph); the rest are marked kPairwiseInconsistent.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "armap/loop/drift_model.hpp"
#include "armap/loop/verifier.hpp"

namespace armap::loop {

// The odometry's pose and path position of each submap, indexed by Submap::index.
struct SubmapOdometry {
  Pose3d T_map_submap;
  double path_m = 0;
};

struct PairwiseParams {
  DriftModel drift;  // the bound on a cycle's error after its odometry stretches
  // Branch-and-bound nodes before the maximum-clique search settles for the best set found so far
  // (PairwiseOutcome::exact false). Dense consistency graphs of a few hundred loops need far fewer.
  std::size_t max_search_nodes = 2'000'000;
};

struct PairwiseOutcome {
  std::vector<std::size_t> kept;      // indices into the results given, ascending
  std::vector<std::size_t> rejected;  // accepted before, now kPairwiseInconsistent
  bool exact = true;                  // the search finished within max_search_nodes
};

// The cycle error of two loops and the bound it must meet. std::out_of_range for a submap index
// outside `odometry`.
PoseDifference cycle_error(const LoopResult& i, const LoopResult& j, std::span<const SubmapOdometry> odometry);
DriftBound cycle_bound(const LoopResult& i, const LoopResult& j, std::span<const SubmapOdometry> odometry,
                       const DriftModel& drift);
bool pairwise_consistent(const LoopResult& i, const LoopResult& j, std::span<const SubmapOdometry> odometry,
                         const DriftModel& drift);

// Among the accepted results, keeps the largest mutually consistent set (ties: the set found first
// in index order, deterministic) and marks the others kPairwiseInconsistent (their information is
// zeroed). Results not accepted are left as they are.
PairwiseOutcome apply_pairwise_consistency(std::vector<LoopResult>& results, std::span<const SubmapOdometry> odometry,
                                           const PairwiseParams& params = {});

}  // namespace armap::loop
