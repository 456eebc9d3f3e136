#include "armap/gicp/kd_tree.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace armap::gicp {
namespace {

// A box's distance is rounded differently from a point's; visiting a box 1e-6 farther than the
// bound costs nothing and keeps the answer independent of the bound a search started from (with or
// without a hint).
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
  for (auto* axis : {&xs_, &ys_, &zs_}) axis->reserve(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    const Eigen::Vector3f& p = points[static_cast<std::size_t>(order[i])];
    xs_.push_back(p.x());
    ys_.push_back(p.y());
    zs_.push_back(p.z());
    position_[static_cast<std::size_t>(order[i])] = static_cast<std::int32_t>(i);
  }
  index_ = std::move(order);
}

std::uint32_t KdTree::build(std::uint32_t begin, std::uint32_t end, std::vector<std::int32_t>& order,
                            std::span<const Eigen::Vector3f> points) {
  const auto self = static_cast<std::uint32_t>(nodes_.size());
  const auto at = [&](std::uint32_t i) -> const Eigen::Vector3f& { return points[static_cast<std::size_t>(order[i])]; };
  Eigen::Vector3f lo = at(begin), hi = at(begin);
  for (std::uint32_t i = begin + 1; i < end; ++i) {
    lo = lo.cwiseMin(at(i));
    hi = hi.cwiseMax(at(i));
  }
  const std::uint32_t count = end - begin;
  nodes_.push_back({{lo.x(), lo.y(), lo.z()}, begin, {hi.x(), hi.y(), hi.z()}, count});
  Eigen::Index axis = 0;
  const float extent = (hi - lo).maxCoeff(&axis);
  if (count <= static_cast<std::uint32_t>(leaf_size_) || extent == 0.0f) return self;

  // Median on the widest axis, ties by index: the tree depends on the input alone, not on how the
  // standard library's nth_element orders equal keys.
  const std::uint32_t mid = begin + count / 2;
  std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                   [&](std::int32_t a, std::int32_t b) {
                     const float ca = points[static_cast<std::size_t>(a)][axis];
                     const float cb = points[static_cast<std::size_t>(b)][axis];
                     return ca < cb || (ca == cb && a < b);
                   });
  build(begin, mid, order, points);
  const std::uint32_t right = build(mid, end, order, points);
  nodes_[self].right = right;
  nodes_[self].count = 0;
  return self;
}



inline float KdTree::box_distance_sq(const Node& n, const Eigen::Vector3f& q) {
  const float gx = std::max(std::max(n.lo[0] - q.x(), q.x() - n.hi[0]), 0.0f);
  const float gy = std::max(std::max(n.lo[1] - q.y(), q.y() - n.hi[1]), 0.0f);
  const float gz = std::max(std::max(n.lo[2] - q.z(), q.z() - n.hi[2]), 0.0f);
  return gx * gx + gy * gy + gz * gz;
}

// Called for a node whose box may hold a closer point.
template <class Collector>
void KdTree::search(std::uint32_t n, const Eigen::Vector3f& q, Collector& c) const {
  const Node& node = nodes_[n];
  if (node.count > 0) {
    const std::uint32_t end = node.right + node.count;
    // In chunks: the distance loop over three coordinate arrays vectorises, the offers do not.
    // dx^2 + (dy^2 + dz^2) in float, the order of Eigen's squaredNorm of a 3-vector: the same value
    // as every other distance in this library (the neighbour graph's), bit for bit.
    constexpr std::uint32_t kChunk = 16;
    float d2[kChunk];
    for (std::uint32_t base = node.right; base < end; base += kChunk) {
      const std::uint32_t count = std::min(kChunk, end - base);
      const float* x = xs_.data() + base;
      const float* y = ys_.data() + base;
      const float* z = zs_.data() + base;
      for (std::uint32_t k = 0; k < count; ++k) {
        const float dx = x[k] - q.x(), dy = y[k] - q.y(), dz = z[k] - q.z();
        d2[k] = dx * dx + (dy * dy + dz * dz);
      }
      for (std::uint32_t k = 0; k < count; ++k) c.offer(d2[k], index_[base + k]);
    }
    return;
  }
  std::uint32_t near_child = n + 1, far_child = node.right;
  float near_d2 = box_distance_sq(nodes_[near_child], q), far_d2 = box_distance_sq(nodes_[far_child], q);
  if (far_d2 < near_d2) {
    std::swap(near_child, far_child);
    std::swap(near_d2, far_d2);
  }
  if (near_d2 <= c.bound() * kPruneSlack) search(near_child, q, c);
  if (far_d2 <= c.bound() * kPruneSlack) search(far_child, q, c);
}

template <class Collector>
void KdTree::start(const Eigen::Vector3f& q, Collector& c) const {
  if (!nodes_.empty() && box_distance_sq(nodes_[0], q) <= c.bound() * kPruneSlack) search(0, q, c);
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
    const auto at = static_cast<std::size_t>(position_[static_cast<std::size_t>(hint)]);
    c.offer((Eigen::Vector3f(xs_[at], ys_[at], zs_[at]) - q).squaredNorm(), hint);
  }
  start(q, c);
  return c.result();
}

std::size_t KdTree::memory_bytes() const {
  return nodes_.capacity() * sizeof(Node) + (xs_.capacity() + ys_.capacity() + zs_.capacity()) * sizeof(float) +
         (index_.capacity() + position_.capacity()) * sizeof(std::int32_t);
}

}  // namespace armap::gicp
