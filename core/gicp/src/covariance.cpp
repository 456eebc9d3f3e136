#include "armap/gicp/covariance.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace armap::gicp {

void validate(const CovarianceParams& p) {
  if (p.neighbours < 3 || p.neighbours > KdTree::kMaxK) throw std::invalid_argument("neighbours in [3, 64]");
  if (!(p.max_neighbour_distance_m > 0.0) || !std::isfinite(p.max_neighbour_distance_m)) {
    throw std::invalid_argument("max_neighbour_distance_m > 0 and finite");
  }
  if (!(p.plane_epsilon > 0.0 && p.plane_epsilon <= 1.0)) throw std::invalid_argument("plane_epsilon in (0, 1]");
}

namespace {

// The normal of the plane through the first n of nn (the caller checked there are n).
bool normal_of(std::span<const Eigen::Vector3f> points, const Neighbour* nn, int n, Eigen::Vector3f& normal) {
  // Two passes (mean, then centred sums) in double: a one-pass sum of squares loses the normal of a
  // flat patch far from the origin to cancellation.
  const auto at = [&](int i) { return points[static_cast<std::size_t>(nn[i].index)].cast<double>(); };
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) mean += at(i);
  mean /= static_cast<double>(n);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d d = at(i) - mean;
    cov.noalias() += d * d.transpose();
  }
  // The closed-form 3x3 solver: README "Normals" measured it against the iterative one.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(cov);
  const Eigen::Vector3d v = eig.eigenvectors().col(0);
  if (!v.allFinite() || !(v.norm() > 0.5)) return false;
  normal = v.normalized().cast<float>();
  return true;
}

}  // namespace

bool estimate_normal(const KdTree& tree, std::span<const Eigen::Vector3f> points, const Eigen::Vector3f& q,
                     const CovarianceParams& params, Eigen::Vector3f& normal) {
  std::array<Neighbour, KdTree::kMaxK> nn;
  const auto r = static_cast<float>(params.max_neighbour_distance_m);
  const int n = tree.knn(q, params.neighbours, r * r, nn.data());
  return n >= params.neighbours && normal_of(points, nn.data(), params.neighbours, normal);
}

void estimate_normals(const KdTree& tree, std::span<const Eigen::Vector3f> points, const CovarianceParams& params,
                      std::vector<Eigen::Vector3f>& normals, std::vector<std::uint8_t>& valid,
                      NeighbourLists* lists) {
  validate(params);
  const int kg = lists != nullptr ? lists->k : 0;
  if (kg < 0 || kg > KdTree::kMaxK) throw std::invalid_argument("estimate_normals: lists->k in [0, 64]");
  normals.assign(points.size(), Eigen::Vector3f::Zero());
  valid.assign(points.size(), 0);
  if (lists != nullptr) {
    lists->index.assign(points.size() * static_cast<std::size_t>(kg), -1);
    lists->radius_sq.assign(points.size(), 0.0f);
  }
  const auto r = static_cast<float>(params.max_neighbour_distance_m);
  const int k = std::max(params.neighbours, kg);
  std::array<Neighbour, KdTree::kMaxK> nn;
  for (const std::int32_t i : tree.leaf_order()) {
    const auto u = static_cast<std::size_t>(i);
    const int n = tree.knn(points[u], k, r * r, nn.data());
    valid[u] = n >= params.neighbours && normal_of(points, nn.data(), params.neighbours, normals[u]) ? 1 : 0;
    if (kg == 0) continue;
    for (int m = 0; m < std::min(n, kg); ++m) lists->index[u * static_cast<std::size_t>(kg) + static_cast<std::size_t>(m)] = nn[static_cast<std::size_t>(m)].index;
    lists->radius_sq[u] = n >= kg ? nn[static_cast<std::size_t>(kg - 1)].distance_sq : r * r;
  }
}

}  // namespace armap::gicp
