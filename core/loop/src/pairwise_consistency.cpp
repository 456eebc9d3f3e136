#include "armap/loop/pairwise_consistency.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace armap::loop {
namespace {

const SubmapOdometry& at(std::span<const SubmapOdometry> odometry, std::size_t index) {
  if (index >= odometry.size())
    throw std::out_of_range("pairwise consistency: submap " + std::to_string(index) + " has no odometry pose (" +
                            std::to_string(odometry.size()) + " given)");
  return odometry[index];
}

Pose3d odometry_between(std::span<const SubmapOdometry> odometry, std::size_t x, std::size_t y) {
  return at(odometry, x).T_map_submap.inverse() * at(odometry, y).T_map_submap;
}

// Maximum clique by branch and bound (Carraghan & Pardalos), candidates ordered by degree.
class MaxClique {
 public:
  MaxClique(const std::vector<std::vector<char>>& adjacent, std::size_t max_nodes)
      : adj_(adjacent), max_nodes_(max_nodes) {}

  std::vector<std::size_t> solve() {
    const std::size_t n = adj_.size();
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::vector<std::size_t> degree(n, 0);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) degree[i] += adj_[i][j] ? 1 : 0;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return degree[a] > degree[b]; });
    std::vector<std::size_t> current;
    expand(current, order);
    std::sort(best_.begin(), best_.end());
    return best_;
  }
  bool exact() const { return nodes_ <= max_nodes_; }

 private:
  void expand(std::vector<std::size_t>& current, std::vector<std::size_t> candidates) {
    while (!candidates.empty()) {
      if (++nodes_ > max_nodes_) return;
      if (current.size() + candidates.size() <= best_.size()) return;  // cannot beat the best
      const std::size_t v = candidates.front();
      candidates.erase(candidates.begin());
      current.push_back(v);
      std::vector<std::size_t> next;
      for (const std::size_t u : candidates)
        if (adj_[v][u]) next.push_back(u);
      if (next.empty()) {
        if (current.size() > best_.size()) best_ = current;
      } else {
        expand(current, std::move(next));
      }
      current.pop_back();
    }
  }

  const std::vector<std::vector<char>>& adj_;
  std::size_t max_nodes_;
  std::size_t nodes_ = 0;
  std::vector<std::size_t> best_;
};

}  // namespace

PoseDifference cycle_error(const LoopResult& i, const LoopResult& j, std::span<const SubmapOdometry> odometry) {
  const Pose3d cycle = i.T_older_newer * odometry_between(odometry, i.candidate.newer, j.candidate.newer) *
                       j.T_older_newer.inverse() * odometry_between(odometry, j.candidate.older, i.candidate.older);
  return pose_difference(Pose3d::identity(), cycle);
}

DriftBound cycle_bound(const LoopResult& i, const LoopResult& j, std::span<const SubmapOdometry> odometry,
                       const DriftModel& drift) {
  const double stretch = std::abs(at(odometry, i.candidate.newer).path_m - at(odometry, j.candidate.newer).path_m) +
                         std::abs(at(odometry, i.candidate.older).path_m - at(odometry, j.candidate.older).path_m);
  return drift_bound(drift, stretch);
}

bool pairwise_consistent(const LoopResult& i, const LoopResult& j, std::span<const SubmapOdometry> odometry,
                         const DriftModel& drift) {
  return within(cycle_error(i, j, odometry), cycle_bound(i, j, odometry, drift));
}

PairwiseOutcome apply_pairwise_consistency(std::vector<LoopResult>& results, std::span<const SubmapOdometry> odometry,
                                           const PairwiseParams& params) {
  validate(params.drift);
  std::vector<std::size_t> accepted;
  for (std::size_t k = 0; k < results.size(); ++k)
    if (results[k].accepted()) accepted.push_back(k);
  const std::size_t n = accepted.size();
  std::vector<std::vector<char>> adj(n, std::vector<char>(n, 0));
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b)
      adj[a][b] = adj[b][a] = pairwise_consistent(results[accepted[a]], results[accepted[b]], odometry, params.drift);
  MaxClique clique(adj, params.max_search_nodes);
  const std::vector<std::size_t> best = clique.solve();
  PairwiseOutcome out;
  out.exact = clique.exact();
  std::vector<char> keep(n, 0);
  for (const std::size_t v : best) keep[v] = 1;
  for (std::size_t a = 0; a < n; ++a) {
    LoopResult& r = results[accepted[a]];
    if (keep[a]) {
      out.kept.push_back(accepted[a]);
    } else {
      r.verdict = Verdict::kPairwiseInconsistent;
      r.information.setZero();
      out.rejected.push_back(accepted[a]);
    }
  }
  return out;
}

}  // namespace armap::loop
