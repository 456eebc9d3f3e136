#include "armap/clock/line_band_bounds.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace armap::clock {
namespace {

TEST(LineBandBounds, HorizontalBandGivesItsLevels) {
  const std::vector<BandPoint> upper{{-100, 10}, {0, 10}};
  const std::vector<BandPoint> lower{{-100, 2}, {0, 2}};
  const auto r = line_band_range(upper, lower, 0.0, 0.0);
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->lo, 2.0, 1e-9);
  EXPECT_NEAR(r->hi, 10.0, 1e-9);
}

TEST(LineBandBounds, SlopeBoundWidensTheRangeAwayFromThePoints) {
  // One pinned point at x = -100 (upper = lower = 5); at x = 0 the value is 5 + slope * 100.
  const std::vector<BandPoint> upper{{-100, 5}};
  const std::vector<BandPoint> lower{{-100, 5}};
  const auto r = line_band_range(upper, lower, 0.01, 0.0);
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->lo, 4.0, 1e-6);
  EXPECT_NEAR(r->hi, 6.0, 1e-6);
}

TEST(LineBandBounds, TwoPinnedPointsFixTheLine) {
  // Points on y = 3 + 0.002 x pinned from both sides: the value at 0 is 3. An exact pin is a
  // single feasible slope, which a search meets only within its resolution: a 1e-6 slack.
  const std::vector<BandPoint> upper{{-1000, 1}, {-500, 2}};
  const std::vector<BandPoint> lower{{-1000, 1}, {-500, 2}};
  const auto r = line_band_range(upper, lower, 0.01, 1e-6);
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->lo, 3.0, 1e-4);
  EXPECT_NEAR(r->hi, 3.0, 1e-4);
  EXPECT_NEAR(r->slope_lo, 0.002, 1e-8);
}

TEST(LineBandBounds, ContradictionIsReported) {
  const std::vector<BandPoint> upper{{0, 0}};
  const std::vector<BandPoint> lower{{0, 1}};
  EXPECT_FALSE(line_band_range(upper, lower, 0.01, 0.0));
  EXPECT_TRUE(line_band_range(upper, lower, 0.01, 0.6));  // slack on both sides closes the gap
  EXPECT_FALSE(line_band_range({}, lower, 0.01, 0.0));
  EXPECT_FALSE(line_band_range(upper, lower, -1.0, 0.0));
}

}  // namespace
}  // namespace armap::clock
