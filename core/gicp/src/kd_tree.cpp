#include "armap/gicp/kd_tree.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace armap::gicp {
namespace {

// Accumulated float rounding of the incremental cell distance is far below this share of a squared
// distance; visiting a cell that is 1e-6 farther than the bound costs nothing and keeps the answer
// independent of the bound a search started from (with or without a hint).
constexpr float kPruneSlack = 1.0f + 1e-6f;

// (distance, index) order: the smaller index wins a tie, so the answer is unique.
bool closer(float d2, std::int32_t index, float than_d2, std::int32_t than_index) {
  return d2 < than_d2 || (d2 == than_d2 && index < than_index);
}

class NearestCollector {
 public:
  explicit NearestCollector(float max_distance_sq) : best_{kNone, max_distance_sq} {}
  void offer(float d2, std::int32_t index) {
    if (closer(d2, index, best_.distance_sq, best_.index)) best_ = {index, d2};
  }
  float bound() const { return best_.distance_sq; }
  Neighbour result() const { return best_.index == kNone ? Neighbour{} : best_; }

 private:
  static constexpr std::int32_t kNone = std::numeric_limits<std::int32_t>::max();
  Neighbour best_;
};

class KnnCollector {
 public:
  KnnCollector(int k, float max_distance_sq, Neighbour* out) : k_(k), max_sq_(max_distance_sq), out_(out) {}
  void offer(float d2, std::int32_t index) {
    if (count_ < k_) {
      if (!(d2 <= max_sq_)) return;
      insert(count_++, d2, index);
    } else if (closer(d2, index, out_[k_ - 1].distance_sq, out_[k_ - 1].index)) {
      insert(k_ - 1, d2, index);
    }
  }
  float bound() const { return count_ < k_ ? max_sq_ : out_[k_ - 1].distance_sq; }
  int count() const { return count_; }

 private:
  // Places (d2, index) at its sorted position among out_[0, slot), overwriting out_[slot].
  void insert(int slot, float d2, std::int32_t index) {
    int i = slot;
    for (; i > 0 && closer(d2, index, out_[i - 1].distance_sq, out_[i - 1].index); --i) out_[i] = out_[i - 1];
    out_[i] = {index, d2};
  }
  int k_;
  float max_sq_;
  Neighbour* out_;
  int count_ = 0;
};

}  // namespace

KdTree::KdTree(std::span<const Eigen::Vector3f> points, int leaf_size) : leaf_size_(leaf_size) {
  if (leaf_size < 1 || leaf_size > 255) throw std::invalid_argument("KdTree: leaf_size in [1, 255]");
  if (points.size() >= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
    throw std::invalid_argument("KdTree: more than 2^31 points");
  }
  std::vector<std::int32_t> order;
  order.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (usable_point(points[i])) order.push_back(static_cast<std::int32_t>(i));
  }
  position_.assign(points.size(), -1);
  if (order.empty()) return;
  nodes_.reserve(2 * order.size() / static_cast<std::size_t>(leaf_size_) + 1);
  build(0, static_cast<std::uint32_t>(order.size()), order, points);
  points_.reserve(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    points_.push_back(points[static_cast<std::size_t>(order[i])]);
    position_[static_cast<std::size_t>(order[i])] = static_cast<std::int32_t>(i);
  }
  index_ = std::move(order);
  min_ = max_ = points_.front();
  for (const auto& p : points_) {
    min_ = min_.cwiseMin(p);
    max_ = max_.cwiseMax(p);
  }
}

std::uint32_t KdTree::build(std::uint32_t begin, std::uint32_t end, std::vector<std::int32_t>& order,
                            std::span<const Eigen::Vector3f> points) {
  const auto self = static_cast<std::uint32_t>(nodes_.size());
  nodes_.push_back({0.0f, begin, kLeaf, static_cast<std::uint16_t>(std::min<std::uint32_t>(end - begin, 65535))});
  const auto at = [&](std::uint32_t i) -> const Eigen::Vector3f& { return points[static_cast<std::size_t>(order[i])]; };
  Eigen::Vector3f lo = at(begin), hi = at(begin);
  for (std::uint32_t i = begin + 1; i < end; ++i) {
    lo = lo.cwiseMin(at(i));
    hi = hi.cwiseMax(at(i));
  }
  Eigen::Index axis = 0;
  const float extent = (hi - lo).maxCoeff(&axis);
  const std::uint32_t count = end - begin;
  if (count <= static_cast<std::uint32_t>(leaf_size_) || (extent == 0.0f && count <= 65535)) return self;

  // Median on the widest axis, ties by index: the tree depends on the input alone, not on how the
  // standard library's nth_element orders equal keys.
  const std::uint32_t mid = begin + count / 2;
  std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                   [&](std::int32_t a, std::int32_t b) {
                     const float ca = points[static_cast<std::size_t>(a)][axis];
                     const float cb = points[static_cast<std::size_t>(b)][axis];
                     return ca < cb || (ca == cb && a < b);
                   });
  const float split = at(mid)[axis];
  build(begin, mid, order, points);
  const std::uint32_t right = build(mid, end, order, points);
  nodes_[self] = {split, right, static_cast<std::uint16_t>(axis), 0};
  return self;
}

template <class Collector>
void KdTree::search(std::uint32_t n, const Eigen::Vector3f& q, Eigen::Vector3f& offsets, float cell_distance_sq,
                    Collector& c) const {
  const Node& node = nodes_[n];
  if (node.axis == kLeaf) {
    const std::uint32_t end = node.right + node.count;
    for (std::uint32_t i = node.right; i < end; ++i) c.offer((points_[i] - q).squaredNorm(), index_[i]);
    return;
  }
  // Left points are <= split, right points >= split: the far side is at least |diff| away on axis.
  const float diff = q[node.axis] - node.split;
  const std::uint32_t near_child = diff < 0.0f ? n + 1 : node.right;
  const std::uint32_t far_child = diff < 0.0f ? node.right : n + 1;
  search(near_child, q, offsets, cell_distance_sq, c);
  const float old = offsets[node.axis];
  const float far_distance_sq = cell_distance_sq - old * old + diff * diff;
  if (far_distance_sq <= c.bound() * kPruneSlack) {
    offsets[node.axis] = diff;
    search(far_child, q, offsets, far_distance_sq, c);
    offsets[node.axis] = old;
  }
}

template <class Collector>
void KdTree::start(const Eigen::Vector3f& q, Collector& c) const {
  if (nodes_.empty()) return;
  Eigen::Vector3f offsets = (min_ - q).cwiseMax(q - max_).cwiseMax(0.0f);
  const float d2 = offsets.squaredNorm();
  if (d2 <= c.bound() * kPruneSlack) search(0, q, offsets, d2, c);
}

int KdTree::knn(const Eigen::Vector3f& q, int k, float max_distance_sq, Neighbour* out) const {
  if (k < 1 || k > kMaxK) throw std::invalid_argument("KdTree::knn: k in [1, 64]");
  if (!usable_point(q) || !(max_distance_sq >= 0.0f)) return 0;
  KnnCollector c(k, max_distance_sq, out);
  start(q, c);
  return c.count();
}

Neighbour KdTree::nearest(const Eigen::Vector3f& q, float max_distance_sq, std::int32_t hint) const {
  if (!usable_point(q) || !(max_distance_sq >= 0.0f)) return {};
  NearestCollector c(max_distance_sq);
  if (hint >= 0 && static_cast<std::size_t>(hint) < position_.size() && position_[static_cast<std::size_t>(hint)] >= 0) {
    c.offer((points_[static_cast<std::size_t>(position_[static_cast<std::size_t>(hint)])] - q).squaredNorm(), hint);
  }
  start(q, c);
  return c.result();
}

std::size_t KdTree::memory_bytes() const {
  return nodes_.capacity() * sizeof(Node) + points_.capacity() * sizeof(Eigen::Vector3f) +
         (index_.capacity() + position_.capacity()) * sizeof(std::int32_t);
}

}  // namespace armap::gicp
