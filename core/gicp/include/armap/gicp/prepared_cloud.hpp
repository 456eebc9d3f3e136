// A cloud ready for GICP: voxel centroids, each with its surface normal (hence its regularised
// covariance, covariance.hpp), and a k-d tree over them. Built once per submap and reused for every
// pair it is registered in, as target or as source.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "armap/gicp/covariance.hpp"
#include "armap/gicp/kd_tree.hpp"
#include "armap/gicp/neighbour_graph.hpp"

namespace armap::gicp {

struct PreprocessParams {
  double voxel_size_m = 0.1;  // 0: the input is used as it is (already voxelised); else [0.001, 100]
  CovarianceParams covariance;
  int leaf_size = 16;  // k-d tree leaf, [1, 255] (README: "k-NN structure")
  // Neighbours kept per point for the nearest-point shortcut (neighbour_graph.hpp), [0, 64]; 0: the
  // k-d tree answers every query. README: "Nearest-point search".
  int graph_neighbours = 10;
};

struct PreprocessCounts {
  std::size_t input = 0;              // points given
  std::size_t usable = 0;             // finite, |coordinate| < 1e6 m
  std::size_t voxels = 0;             // after downsampling (= usable when voxel_size_m is 0)
  std::size_t without_normal = 0;     // dropped: fewer than k neighbours within the distance
};

struct PreparedCloud {
  std::vector<Eigen::Vector3f> points;   // voxel order (voxel_grid.hpp)
  std::vector<Eigen::Vector3f> normals;  // unit, one per point
  double plane_epsilon = 1e-3;           // covariance of point i: plane_covariance(normals[i], plane_epsilon)
  KdTree tree;                           // over points
  NeighbourGraph graph;                  // over points (empty when graph_neighbours is 0)
  PreprocessCounts counts;

  // The nearest point within max_distance_sq of q (index -1: none), exactly the tree's answer;
  // hint: a point likely near q (makes it faster, never changes it).
  Neighbour nearest(const Eigen::Vector3f& q, float max_distance_sq, std::int32_t hint = -1) const {
    Neighbour best;
    if (graph.nearest(points, q, max_distance_sq, hint, best)) return best;
    return tree.nearest(q, max_distance_sq, best.index >= 0 ? best.index : hint);
  }
  std::size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
  // Heap bytes held (capacity): points, normals, tree and graph.
  std::size_t memory_bytes() const {
    return (points.capacity() + normals.capacity()) * sizeof(Eigen::Vector3f) + tree.memory_bytes() +
           graph.memory_bytes();
  }
  Eigen::Matrix3d covariance(std::size_t i) const {
    return plane_covariance(normals[i].cast<double>(), plane_epsilon);
  }
};

// Voxelises, estimates the normals and keeps the points that have one. Bad points are ignored;
// invalid parameters throw std::invalid_argument. Deterministic.
PreparedCloud preprocess(std::span<const Eigen::Vector3f> points, const PreprocessParams& params = {});

}  // namespace armap::gicp
