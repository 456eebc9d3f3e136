// Local surface covariances for GICP (Segal, Haehnel & Thrun, RSS 2009, sec. III-B): each point's k
// nearest neighbours give a plane, and the point's covariance is that plane's, regularised to
// eigenvalues (epsilon, 1, 1) along (normal, plane, plane), as small_gicp's "plane" regularisation.
// So the covariance is a function of the unit normal alone: C = I - (1 - epsilon) n n^T [m^2].
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "armap/gicp/kd_tree.hpp"

namespace armap::gicp {

struct CovarianceParams {
  int neighbours = 20;                    // k, the point itself included, in [3, 64] (README: "k")
  double max_neighbour_distance_m = 1.0;  // a point with fewer than k neighbours this close gets none
  double plane_epsilon = 1e-3;            // eigenvalue along the normal, in (0, 1]
};

// Throws std::invalid_argument unless every field is in its range.
void validate(const CovarianceParams& params);

// The eigenvector of the smallest eigenvalue of the covariance of q's k nearest points in tree
// (built over points), or false when fewer than k lie within max_neighbour_distance_m.
bool estimate_normal(const KdTree& tree, std::span<const Eigen::Vector3f> points, const Eigen::Vector3f& q,
                     const CovarianceParams& params, Eigen::Vector3f& normal);

// Each point's lists->k nearest points (-1 past the last found) and r^2, the squared distance of
// the k-th, or max_neighbour_distance_m^2 when fewer were found: every point nearer than r is in
// the list (neighbour_graph.hpp).
struct NeighbourLists {
  int k = 0;  // in [0, 64]
  std::vector<std::int32_t> index;
  std::vector<float> radius_sq;
};

// The normal of every point (tree built over points) in `normals`, and 1 in `valid` where it
// exists; queries are issued in the tree's leaf order. With `lists`, the same queries also fill
// each point's nearest neighbours.
void estimate_normals(const KdTree& tree, std::span<const Eigen::Vector3f> points, const CovarianceParams& params,
                      std::vector<Eigen::Vector3f>& normals, std::vector<std::uint8_t>& valid,
                      NeighbourLists* lists = nullptr);

// The regularised covariance of a point with this unit normal: eigenvalues (epsilon, 1, 1).
inline Eigen::Matrix3d plane_covariance(const Eigen::Vector3d& normal, double epsilon) {
  return Eigen::Matrix3d::Identity() - (1.0 - epsilon) * normal * normal.transpose();
}

}  // namespace armap::gicp
