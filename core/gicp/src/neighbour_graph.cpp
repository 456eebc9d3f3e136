#include "armap/gicp/neighbour_graph.hpp"

#include <stdexcept>

namespace armap::gicp {
namespace {

// Float rounding of the squared distances is ~1e-7 relative; the proof asks for this much margin.
constexpr float kProofMargin = 1.0f + 1e-5f;

}  // namespace

NeighbourGraph::NeighbourGraph(int k, std::vector<std::int32_t> neighbours, std::vector<float> radius_sq)
    : k_(k), neighbours_(std::move(neighbours)), radius_sq_(std::move(radius_sq)) {
  if (k < 0 || neighbours_.size() != static_cast<std::size_t>(k) * radius_sq_.size()) {
    throw std::invalid_argument("NeighbourGraph: k neighbours per radius");
  }
}

bool NeighbourGraph::nearest(std::span<const Eigen::Vector3f> points, const Eigen::Vector3f& q, float max_distance_sq,
                             std::int32_t start, Neighbour& best, int max_steps) const {
  best = {};
  if (k_ == 0 || start < 0 || static_cast<std::size_t>(start) >= radius_sq_.size()) return false;
  std::int32_t j = start;
  float dj = (points[static_cast<std::size_t>(j)] - q).squaredNorm();
  for (int step = 0; step < max_steps; ++step) {
    const std::int32_t* list = neighbours_.data() + static_cast<std::size_t>(j) * static_cast<std::size_t>(k_);
    std::int32_t next = j;
    float dn = dj;
    for (int m = 0; m < k_ && list[m] >= 0; ++m) {
      const float d = (points[static_cast<std::size_t>(list[m])] - q).squaredNorm();
      if (d < dn || (d == dn && list[m] < next)) {
        dn = d;
        next = list[m];
      }
    }
    if (next == j) {  // j is the nearest among itself and its neighbours
      const bool proven = 4.0f * dj * kProofMargin < radius_sq_[static_cast<std::size_t>(j)];
      best = dj <= max_distance_sq ? Neighbour{j, dj} : Neighbour{};
      if (!proven) best = {j, dj};
      return proven;
    }
    j = next;
    dj = dn;
  }
  best = {j, dj};
  return false;
}

}  // namespace armap::gicp
