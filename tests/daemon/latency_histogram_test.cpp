#include "armap/daemon/latency_histogram.hpp"

#include <gtest/gtest.h>

namespace armap::daemon {
namespace {

TEST(LatencyHistogram, QuantilesAreTheBinsOfTheRankedSamples) {
  LatencyHistogram h;
  EXPECT_EQ(h.describe(), "none");
  EXPECT_EQ(h.quantile_ms(0.5), 0.0);
  for (int i = 1; i <= 100; ++i) h.add(i * 0.5);  // 0.5 .. 50 ms
  EXPECT_EQ(h.count(), 100U);
  EXPECT_DOUBLE_EQ(h.quantile_ms(0.5), 25.0);   // rank 49: the 50th sample, 25.0 ms
  EXPECT_DOUBLE_EQ(h.quantile_ms(0.99), 49.5);  // rank 98
  EXPECT_DOUBLE_EQ(h.max_ms(), 50.0);
  EXPECT_EQ(h.describe(), "p50 25.0 ms, p99 49.5 ms, max 50.0 ms");
}

TEST(LatencyHistogram, OutOfRangeSamplesLandInTheEndBins) {
  LatencyHistogram h;
  h.add(-3.0);   // a clock model off by a little: counted at 0
  h.add(5000.0);  // past 1 s: the last bin, the max still exact
  EXPECT_DOUBLE_EQ(h.quantile_ms(0.0), 0.0);
  EXPECT_DOUBLE_EQ(h.quantile_ms(1.0), 1000.0);
  EXPECT_DOUBLE_EQ(h.max_ms(), 5000.0);
}

}  // namespace
}  // namespace armap::daemon
