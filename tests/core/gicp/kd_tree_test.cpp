#include "armap/gicp/kd_tree.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "armap/test/random_points.hpp"

namespace armap::gicp {
namespace {

using test::random_points;

// Points on two crossing planes with a few duplicates: the kind of cloud a voxelised room gives,
// with exact ties.
std::vector<Eigen::Vector3f> surface_points() {
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 60; ++i)
    for (int j = 0; j < 60; ++j) {
      pts.emplace_back(0.1f * static_cast<float>(i), 0.1f * static_cast<float>(j), 0.0f);
      pts.emplace_back(0.1f * static_cast<float>(i), 0.0f, 0.1f * static_cast<float>(j));
    }
  for (int i = 0; i < 50; ++i) pts.push_back(pts[static_cast<std::size_t>(37 * i)]);
  return pts;
}

// The reference: every point, ordered by (distance, index).
std::vector<Neighbour> brute_force(const std::vector<Eigen::Vector3f>& pts, const Eigen::Vector3f& q, int k,
                                   float max_sq) {
  std::vector<Neighbour> all;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const float d2 = (pts[i] - q).squaredNorm();
    if (d2 <= max_sq) all.push_back({static_cast<std::int32_t>(i), d2});
  }
  std::sort(all.begin(), all.end(), [](const Neighbour& a, const Neighbour& b) {
    return a.distance_sq < b.distance_sq || (a.distance_sq == b.distance_sq && a.index < b.index);
  });
  if (all.size() > static_cast<std::size_t>(k)) all.resize(static_cast<std::size_t>(k));
  return all;
}

void expect_same(const std::vector<Neighbour>& expected, const Neighbour* got, int n) {
  ASSERT_EQ(static_cast<std::size_t>(n), expected.size());
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(got[i].index, expected[static_cast<std::size_t>(i)].index) << "rank " << i;
    EXPECT_EQ(got[i].distance_sq, expected[static_cast<std::size_t>(i)].distance_sq);
  }
}

TEST(KdTree, KnnAgreesWithBruteForceOnRandomPoints) {
  const auto pts = random_points(5000, 5.0f, 1);
  for (const int leaf : {1, 8, 32}) {
    const KdTree tree(pts, leaf);
    ASSERT_EQ(tree.size(), pts.size());
    std::vector<Neighbour> out(KdTree::kMaxK);
    for (const auto& q : random_points(300, 5.5f, 2)) {
      for (const int k : {1, 5, 20, 64}) {
        for (const float r : {0.3f, 1.0f, std::numeric_limits<float>::infinity()}) {
          const int n = tree.knn(q, k, r * r, out.data());
          expect_same(brute_force(pts, q, k, r * r), out.data(), n);
        }
      }
    }
  }
}

TEST(KdTree, KnnAndNearestAgreeWithBruteForceOnSurfacesWithTies) {
  const auto pts = surface_points();
  const KdTree tree(pts);
  std::vector<Neighbour> out(KdTree::kMaxK);
  // Queries on the grid (many exact ties) and off it.
  std::vector<Eigen::Vector3f> queries(pts.begin(), pts.begin() + 400);
  for (const auto& q : random_points(400, 3.0f, 3)) queries.push_back(q + Eigen::Vector3f(3.0f, 3.0f, 0.0f));
  for (const auto& q : queries) {
    const int n = tree.knn(q, 20, 1.0f, out.data());
    expect_same(brute_force(pts, q, 20, 1.0f), out.data(), n);
    const auto best = brute_force(pts, q, 1, 0.25f);
    const Neighbour nn = tree.nearest(q, 0.25f);
    if (best.empty()) {
      EXPECT_EQ(nn.index, -1);
    } else {
      EXPECT_EQ(nn.index, best[0].index);
      EXPECT_EQ(nn.distance_sq, best[0].distance_sq);
    }
  }
}

TEST(KdTree, AHintMakesNoDifferenceToTheAnswer) {
  const auto pts = surface_points();
  const KdTree tree(pts);
  std::mt19937 rng(4);
  std::uniform_int_distribution<int> pick(-1, static_cast<int>(pts.size()) - 1);
  for (const auto& q : random_points(2000, 3.0f, 5)) {
    const Eigen::Vector3f p = q + Eigen::Vector3f(3.0f, 3.0f, 0.0f);
    const Neighbour cold = tree.nearest(p, 0.5f);
    for (int h = 0; h < 4; ++h) {
      const Neighbour warm = tree.nearest(p, 0.5f, pick(rng));
      EXPECT_EQ(warm.index, cold.index);
      EXPECT_EQ(warm.distance_sq, cold.distance_sq);
    }
    // A hint out of range or farther than the radius is ignored.
    EXPECT_EQ(tree.nearest(p, 0.5f, 1 << 30).index, cold.index);
  }
}

TEST(KdTree, BadPointsAreLeftOutAndIndicesStillReferToTheInput) {
  auto pts = random_points(1000, 2.0f, 6);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  pts[3] = {nan, 0.0f, 0.0f};
  pts[10] = {0.0f, inf, 0.0f};
  pts[500] = {0.0f, 0.0f, 2.0e6f};
  const KdTree tree(pts);
  EXPECT_EQ(tree.size(), pts.size() - 3);
  std::vector<Neighbour> out(64);
  const int n = tree.knn(Eigen::Vector3f::Zero(), 64, 100.0f, out.data());
  ASSERT_EQ(n, 64);
  for (int i = 0; i < n; ++i) {
    EXPECT_TRUE(out[static_cast<std::size_t>(i)].index != 3 && out[static_cast<std::size_t>(i)].index != 10 &&
                out[static_cast<std::size_t>(i)].index != 500);
  }
  // The bad point as a hint is not used either.
  EXPECT_NE(tree.nearest(Eigen::Vector3f::Zero(), 100.0f, 3).index, 3);
}

TEST(KdTree, HostileQueriesAndEmptyTreesReturnNothing) {
  const auto pts = random_points(100, 1.0f, 7);
  const KdTree tree(pts);
  std::vector<Neighbour> out(8);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(tree.knn({nan, 0.0f, 0.0f}, 8, 1.0f, out.data()), 0);
  EXPECT_EQ(tree.knn({0.0f, 0.0f, 0.0f}, 8, nan, out.data()), 0);
  EXPECT_EQ(tree.knn({0.0f, 0.0f, 0.0f}, 8, -1.0f, out.data()), 0);
  EXPECT_EQ(tree.nearest({0.0f, 3.0e6f, 0.0f}, 1e30f).index, -1);
  EXPECT_EQ(tree.nearest({100.0f, 0.0f, 0.0f}, 1.0f).index, -1);  // nothing within the radius
  const KdTree empty(std::vector<Eigen::Vector3f>{});
  EXPECT_TRUE(empty.empty());
  EXPECT_EQ(empty.knn(Eigen::Vector3f::Zero(), 8, 1.0f, out.data()), 0);
  EXPECT_EQ(empty.nearest(Eigen::Vector3f::Zero(), 1.0f, 0).index, -1);
  EXPECT_THROW(tree.knn(Eigen::Vector3f::Zero(), 0, 1.0f, out.data()), std::invalid_argument);
  EXPECT_THROW(tree.knn(Eigen::Vector3f::Zero(), 65, 1.0f, out.data()), std::invalid_argument);
  EXPECT_THROW(KdTree(pts, 0), std::invalid_argument);
  EXPECT_THROW(KdTree(pts, 256), std::invalid_argument);
}

TEST(KdTree, ManyIdenticalPointsStillSplitAndAnswer) {
  std::vector<Eigen::Vector3f> pts(70000, Eigen::Vector3f(1.0f, 2.0f, 3.0f));
  pts.emplace_back(1.5f, 2.0f, 3.0f);
  const KdTree tree(pts);
  std::vector<Neighbour> out(3);
  ASSERT_EQ(tree.knn({1.0f, 2.0f, 3.0f}, 3, 1.0f, out.data()), 3);
  EXPECT_EQ(out[0].index, 0);  // ties: smallest index first
  EXPECT_EQ(out[2].index, 2);
  EXPECT_EQ(tree.nearest({1.6f, 2.0f, 3.0f}, 1.0f).index, 70000);
}

}  // namespace
}  // namespace armap::gicp
