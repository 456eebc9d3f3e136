// A static k-d tree over 3-D points for exact k-nearest and nearest-within-radius queries.
//
// Why a tree and not core/registration's VoxelHash (README, "k-NN structure"): a submap is built
// once and queried ~10^5 times, never edited, so a structure that adapts to the point density
// (median splits) beats fixed cells, and it has no radius cap.
// Layout: one array of nodes in depth-first order (an inner node's left child is the next node, so
// only the right child is stored), each with the bounding box of its points, and the points copied
// into leaf order as three coordinate arrays, so a leaf's points are contiguous and its distance
// loop vectorises. A query visits the child whose box is nearer
// first and the other only if its box can still hold a closer point.
// Ties: of two points at the same distance the one with the smaller index is nearer, so every
// answer is the unique (distance, index) order and does not depend on how the tree was walked.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace armap::gicp {

// Points with a coordinate of this magnitude or more (or not finite) are left out of every
// structure in this library: the same bound as core/registration's.
inline constexpr float kMaxAbsCoordinateM = 1.0e6f;
inline bool usable_point(const Eigen::Vector3f& p) {
  return p.allFinite() && p.cwiseAbs().maxCoeff() < kMaxAbsCoordinateM;
}

struct Neighbour {
  std::int32_t index = -1;  // into the points the tree was built from
  float distance_sq = 0.0f;
};

class KdTree {
 public:
  static constexpr int kMaxK = 64;

  KdTree() = default;
  // Builds over the usable points (usable_point()); the rest are not in the tree. leaf_size in
  // [1, 255] (README: "k-NN structure").
  explicit KdTree(std::span<const Eigen::Vector3f> points, int leaf_size = 16);

  // Up to k (in [1, kMaxK]) points within max_distance_sq of q, nearest first, written to out
  // (which must hold k). Returns the count.
  int knn(const Eigen::Vector3f& q, int k, float max_distance_sq, Neighbour* out) const;
  // The nearest point within max_distance_sq of q (index -1 when none). hint: the index of a point
  // likely to be near (the previous answer of a query that moved a little), or -1; it only makes
  // the search faster, never changes its answer.
  Neighbour nearest(const Eigen::Vector3f& q, float max_distance_sq, std::int32_t hint = -1) const;

  // Input indices in leaf order: queries issued in this order walk the tree coherently.
  std::span<const std::int32_t> leaf_order() const { return index_; }
  std::size_t size() const { return index_.size(); }
  bool empty() const { return index_.empty(); }
  std::size_t memory_bytes() const;

 private:
  // 32 bytes: the tight bounding box of the node's points, so a query far from every surface
  // prunes whole subtrees (README: "k-NN structure").
  struct Node {
    float lo[3];
    std::uint32_t right;  // inner: index of the right child (the left one is the next node); leaf: first point
    float hi[3];
    std::uint32_t count;  // leaf: number of points; inner: 0
  };

  std::uint32_t build(std::uint32_t begin, std::uint32_t end, std::vector<std::int32_t>& order,
                      std::span<const Eigen::Vector3f> points);
  template <class Collector>
  void search(std::uint32_t node, const Eigen::Vector3f& q, Collector& c) const;
  template <class Collector>
  void start(const Eigen::Vector3f& q, Collector& c) const;
  static float box_distance_sq(const Node& n, const Eigen::Vector3f& q);

  int leaf_size_ = 8;
  std::vector<Node> nodes_;
  std::vector<float> xs_, ys_, zs_;      // coordinates in leaf order (README: "k-NN structure")
  std::vector<std::int32_t> index_;      // leaf order -> input index
  std::vector<std::int32_t> position_;   // input index -> leaf order (-1: not in the tree)
};

}  // namespace armap::gicp
