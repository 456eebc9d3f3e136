// FeatureExtractor::extract() allocates nothing once its buffers (and the output's) have grown
// to the largest scan: the odometry calls it twice per 100 ms on the daemon's hot path.
#include <gtest/gtest.h>

#include "armap/features/feature_extractor.hpp"
#include "armap/test/counting_allocator.hpp"
#include "synthetic_ring.hpp"

namespace armap::features {
namespace {

TEST(FeatureAllocation, NoAllocationAfterWarmUp) {
  Scan scan;
  for (std::uint16_t r = 0; r < 16; ++r) {
    const test::World2d w{{{4.0 + 0.1 * r, -6, 4.0 + 0.1 * r, 3}, {4.0 + 0.1 * r, 3, -6, 3}}, {{2, -1, 0.1}}};
    test::add_ring(w, -40.0, 100.0, scan.points, r, 0.01, r + 1u);
  }
  Scan smaller = scan;
  smaller.points.resize(scan.points.size() / 2);
  FeatureExtractor fx;
  ScanFeatures out;
  std::vector<PointClass> classes;
  fx.extract(scan, out, &classes);  // warm-up: the largest scan
  ASSERT_GT(out.edges.size(), 0u);
  const std::uint64_t before = armap::test::allocation_count();
  for (int i = 0; i < 5; ++i) {
    fx.extract(smaller, out, &classes);
    fx.extract(scan, out, &classes);
  }
  EXPECT_EQ(armap::test::allocation_count(), before);
}

}  // namespace
}  // namespace armap::features
