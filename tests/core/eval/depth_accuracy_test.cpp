// Depth maps against the truth (depth_accuracy.hpp): errors over the pixels both have, invented
// and missing depth counted apart, a pool of images, and images of different sizes refused.
#include <cstdint>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "armap/eval/depth_accuracy.hpp"

namespace armap::eval {
namespace {

TEST(DepthAccuracy, CountsErrorsInventedAndMissingDepth) {
  //                                    both: errors 0, 30, 60, 200 mm       invented  missing  neither
  const std::vector<std::uint16_t> est = {3000, 2030, 1060, 5200,             1500,     0,       0};
  const std::vector<std::uint16_t> truth = {3000, 2000, 1000, 5000,           0,        4000,    0};
  const DepthAccuracy a = depth_accuracy(est, truth);
  EXPECT_EQ(a.pixels, 7u);
  EXPECT_EQ(a.truth_pixels, 5u);
  EXPECT_EQ(a.both, 4u);
  EXPECT_EQ(a.invented, 1u);
  EXPECT_EQ(a.missing, 1u);
  EXPECT_NEAR(a.mean_abs_m, (0.0 + 0.03 + 0.06 + 0.2) / 4.0, 1e-12);
  EXPECT_NEAR(a.median_abs_m, 0.045, 1e-12);  // the mean of the middle two: 30 and 60 mm
  EXPECT_EQ(a.within_5cm, 2u);
  EXPECT_EQ(a.within_10cm, 3u);
  EXPECT_NEAR(a.share_invented(), 1.0 / 7.0, 1e-12);
  EXPECT_NEAR(a.share_missing(), 1.0 / 5.0, 1e-12);
  EXPECT_NEAR(a.share_within_10cm(), 0.75, 1e-12);
}

TEST(DepthAccuracy, PoolsImagesAndRefusesMismatchedSizes) {
  DepthAccuracyPool pool;
  pool.add(std::vector<std::uint16_t>{1000, 1010}, std::vector<std::uint16_t>{1000, 1000});
  pool.add(std::vector<std::uint16_t>{2000}, std::vector<std::uint16_t>{2100});
  const DepthAccuracy a = pool.total();
  EXPECT_EQ(pool.images(), 2u);
  EXPECT_EQ(a.both, 3u);
  EXPECT_NEAR(a.median_abs_m, 0.010, 1e-12);
  EXPECT_NEAR(a.mean_abs_m, 0.110 / 3.0, 1e-12);
  EXPECT_THROW(depth_accuracy(std::vector<std::uint16_t>(3), std::vector<std::uint16_t>(4)), std::invalid_argument);
  const DepthAccuracy empty = DepthAccuracyPool{}.total();
  EXPECT_EQ(empty.both, 0u);
  EXPECT_EQ(empty.share_invented(), 0.0);
}

}  // namespace
}  // namespace armap::eval
