#include "armap/gicp/covariance.hpp"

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

bool estimate_normal(const KdTree& tree, std::span<const Eigen::Vector3f> points, const Eigen::Vector3f& q,
                     const CovarianceParams& params, Eigen::Vector3f& normal) {
  std::array<Neighbour, KdTree::kMaxK> nn;
  const auto r = static_cast<float>(params.max_neighbour_distance_m);
  const int n = tree.knn(q, params.neighbours, r * r, nn.data());
  if (n < params.neighbours) return false;
  // Two passes (mean, then centred sums) in double: a one-pass sum of squares loses the normal of a
  // flat patch far from the origin to cancellation.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) mean += points[static_cast<std::size_t>(nn[static_cast<std::size_t>(i)].index)].cast<double>();
  mean /= static_cast<double>(n);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d d = points[static_cast<std::size_t>(nn[static_cast<std::size_t>(i)].index)].cast<double>() - mean;
    cov.noalias() += d * d.transpose();
  }
  // The closed-form 3x3 solver: README "Normals" measured it against the iterative one.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(cov);
  const Eigen::Vector3d v = eig.eigenvectors().col(0);
  if (!v.allFinite()) return false;
  normal = v.normalized().cast<float>();
  return true;
}

void estimate_normals(const KdTree& tree, std::span<const Eigen::Vector3f> points, const CovarianceParams& params,
                      std::vector<Eigen::Vector3f>& normals, std::vector<std::uint8_t>& valid) {
  validate(params);
  normals.assign(points.size(), Eigen::Vector3f::Zero());
  valid.assign(points.size(), 0);
  for (const std::int32_t i : tree.leaf_order()) {
    const auto u = static_cast<std::size_t>(i);
    valid[u] = estimate_normal(tree, points, points[u], params, normals[u]) ? 1 : 0;
  }
}

}  // namespace armap::gicp
