#include "armap/gicp/neighbour_graph.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "armap/gicp/prepared_cloud.hpp"

namespace armap::gicp {
namespace {

// Two walls and a floor sampled every 0.1 m with 1 cm noise, and a few far points: a voxelised room.
std::vector<Eigen::Vector3f> room_points() {
  std::mt19937 rng(1);
  std::normal_distribution<float> g(0.0f, 0.01f);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 60; ++i)
    for (int j = 0; j < 30; ++j) {
      const float a = 0.1f * static_cast<float>(i), b = 0.1f * static_cast<float>(j);
      pts.emplace_back(a, b, g(rng));
      pts.emplace_back(a, g(rng), b);
      pts.emplace_back(g(rng), a * 0.5f, b);
    }
  pts.emplace_back(20.0f, 20.0f, 20.0f);  // isolated: dropped by preprocess
  return pts;
}

// Whatever the hint (its own last answer, a neighbour's, a far point's, none), the cloud's nearest
// point is the tree's, bit for bit, and the graph proves most near queries on its own.
TEST(NeighbourGraph, TheShortcutGivesTheTreesAnswerForEveryHint) {
  PreprocessParams params;
  params.voxel_size_m = 0.0;
  const PreparedCloud cloud = preprocess(room_points(), params);
  ASSERT_EQ(cloud.counts.without_normal, 1u);
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(-0.5f, 6.5f);
  std::normal_distribution<float> g(0.0f, 0.05f);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(cloud.size()) - 1);
  int proven = 0, near_queries = 0;
  for (int n = 0; n < 20000; ++n) {
    // Half the queries near the surfaces, half anywhere.
    const Eigen::Vector3f q = n % 2 == 0 ? Eigen::Vector3f(cloud.points[static_cast<std::size_t>(pick(rng))] +
                                                           Eigen::Vector3f(g(rng), g(rng), g(rng)))
                                         : Eigen::Vector3f(u(rng), u(rng), u(rng) * 0.5f);
    for (const float max_sq : {0.04f, 1.0f}) {
      const Neighbour expected = cloud.tree.nearest(q, max_sq);
      const std::int32_t hints[] = {-1, expected.index, pick(rng), expected.index >= 0 ? expected.index / 2 : 0};
      for (const std::int32_t hint : hints) {
        const Neighbour got = cloud.nearest(q, max_sq, hint);
        ASSERT_EQ(got.index, expected.index) << n << " hint " << hint;
        ASSERT_EQ(got.distance_sq, expected.distance_sq);
      }
      if (n % 2 == 0 && expected.index >= 0) {
        Neighbour best;
        ++near_queries;
        proven += cloud.graph.nearest(cloud.points, q, max_sq, expected.index, best) ? 1 : 0;
      }
    }
  }
  // 5 cm off a surface sampled every 10 cm, k = 10: most are proven without the tree.
  EXPECT_GT(proven, near_queries / 2);
}

TEST(NeighbourGraph, WithoutAGraphOrAHintTheTreeAnswers) {
  PreprocessParams params;
  params.voxel_size_m = 0.0;
  params.graph_neighbours = 0;
  const PreparedCloud cloud = preprocess(room_points(), params);
  EXPECT_TRUE(cloud.graph.empty());
  const Eigen::Vector3f q(1.0f, 1.0f, 0.05f);
  EXPECT_EQ(cloud.nearest(q, 1.0f, 3).index, cloud.tree.nearest(q, 1.0f).index);
  Neighbour best;
  EXPECT_FALSE(cloud.graph.nearest(cloud.points, q, 1.0f, 3, best));
  EXPECT_THROW(NeighbourGraph(3, std::vector<std::int32_t>(5), std::vector<float>(2)), std::invalid_argument);
}

}  // namespace
}  // namespace armap::gicp
