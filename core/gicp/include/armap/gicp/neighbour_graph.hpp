// Each point's k nearest neighbours (kept from the covariance estimation), used as an exact shortcut
// for nearest-point queries whose answer is near a known point (the previous iteration's match).
//
// Exactness: N(j) holds every point closer to p_j than r_j (the k-th neighbour's distance, or the
// search radius when fewer were found). If j is the nearest to q among {j} and N(j), and
// 2 |q - p_j| < r_j, then any point x at least as near to q has |x - p_j| <= |x - q| + |q - p_j|
// <= 2 |q - p_j| < r_j, so x is in N(j): j is the nearest point of the whole cloud. A greedy walk
// over the graph finds such a j from a nearby start in one or two steps; when the test fails the
// caller asks the k-d tree, with the walk's best point as its hint.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "armap/gicp/kd_tree.hpp"

namespace armap::gicp {

class NeighbourGraph {
 public:
  NeighbourGraph() = default;
  // neighbours: k per point (-1 where fewer), radius_sq: r_j^2 per point (see above).
  NeighbourGraph(int k, std::vector<std::int32_t> neighbours, std::vector<float> radius_sq);

  // From start, walks to the nearest neighbour of the current point while that is nearer to q (at
  // most max_steps). Returns true when the answer is proven exact: then `best` is the nearest point
  // within max_distance_sq (index -1: none that near), in the k-d tree's (distance, index) order.
  // Returns false otherwise, `best` then being the nearest point met (a hint).
  bool nearest(std::span<const Eigen::Vector3f> points, const Eigen::Vector3f& q, float max_distance_sq,
               std::int32_t start, Neighbour& best, int max_steps = 4) const;

  int k() const { return k_; }
  bool empty() const { return k_ == 0; }
  std::size_t memory_bytes() const {
    return neighbours_.capacity() * sizeof(std::int32_t) + radius_sq_.capacity() * sizeof(float);
  }

 private:
  int k_ = 0;
  std::vector<std::int32_t> neighbours_;
  std::vector<float> radius_sq_;
};

}  // namespace armap::gicp
