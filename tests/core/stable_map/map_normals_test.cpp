// Normals of a fused map: a plane's normal from its voxel centroids, turned toward the sensor; no
// normal where the neighbours are too few or collinear; bad parameters refused.
#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "armap/stable_map/map_fusion.hpp"
#include "armap/stable_map/map_normals.hpp"

namespace armap::stable_map {
namespace {

using V = Eigen::Vector3f;

TEST(MapNormals, APlaneSeenFromOneSideHasItsNormalFacingTheSensor) {
  FusionParams p;
  p.tau = 0;
  p.free_space = false;
  MapFusion map(p);
  // A tilted plane z = 0.2 x + 1 sampled every 1 cm over 1 x 1 m, the sensor above it.
  std::vector<V> pts;
  for (int i = 0; i < 100; ++i) {
    for (int j = 0; j < 100; ++j) {
      const float x = 0.01f * static_cast<float>(i) + 0.003f, y = 0.01f * static_cast<float>(j) + 0.004f;
      pts.emplace_back(x, y, 0.2f * x + 1.0f);
    }
  }
  map.add_scan(pts, std::vector<V>{{0.5f, 0.5f, 5.0f}});
  const std::vector<MapPoint> out = map.output();
  const std::vector<V> n = estimate_normals(out);
  ASSERT_EQ(n.size(), out.size());
  const V expected = V(-0.2f, 0.0f, 1.0f).normalized();
  std::size_t good = 0;
  for (std::size_t i = 0; i < n.size(); ++i) good += n[i].dot(expected) > 0.995f;
  EXPECT_GT(good, out.size() * 95 / 100);  // every one but a few at the corners

  // Ranges of points handed out by a runner (armap-map's threads) give the same normals.
  std::size_t calls = 0;
  const RangeRunner in_sevens = [&calls](std::size_t count, const std::function<void(std::size_t, std::size_t)>& f) {
    for (std::size_t b = 0; b < count; b += 7, ++calls) f(b, std::min(count, b + 7));
  };
  EXPECT_EQ(estimate_normals(out, NormalParams{}, in_sevens), n);
  EXPECT_GT(calls, 1u);

  // Seen from below, the same plane's normals point down.
  MapFusion below(p);
  below.add_scan(pts, std::vector<V>{{0.5f, 0.5f, -3.0f}});
  const std::vector<V> nb = estimate_normals(below.output());
  EXPECT_LT(nb[nb.size() / 2].dot(expected), -0.995f);
}

TEST(MapNormals, TooFewOrCollinearNeighboursGiveNoNormal) {
  std::vector<MapPoint> line;
  for (int i = 0; i < 10; ++i) line.push_back({V(0.05f * static_cast<float>(i), 0, 0), 1, 1, V::Zero()});
  line.push_back({V(5, 5, 5), 1, 1, V::Zero()});  // alone
  const std::vector<V> n = estimate_normals(line);
  for (const V& v : n) EXPECT_EQ(v, V::Zero());
}

TEST(MapNormals, InvalidParametersThrow) {
  const std::vector<MapPoint> none;
  EXPECT_THROW(estimate_normals(none, {0.0, 5}), std::invalid_argument);
  EXPECT_THROW(estimate_normals(none, {std::nan(""), 5}), std::invalid_argument);
  EXPECT_THROW(estimate_normals(none, {0.1, 2}), std::invalid_argument);
}

}  // namespace
}  // namespace armap::stable_map
