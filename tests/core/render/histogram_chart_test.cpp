// The histogram: counts per bin and overflow exactly, bars as tall as their share.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "armap/render/histogram_chart.hpp"

namespace armap::render {
namespace {

TEST(Histogram, CountsBinsOverflowAndSkipsNan) {
  const std::vector<float> v = {0.0f, 0.1f, 0.2f, 0.25f, 0.3f, 0.5f, 0.6f, -0.1f, std::nanf("")};
  const Histogram h = count_histogram(v, 0.0, 0.5, 2);
  EXPECT_EQ(h.total, 8u);
  EXPECT_EQ(h.counts, (std::vector<std::size_t>{3, 3}));  // 0.5 itself goes into the last bin
  EXPECT_EQ(h.below, 1u);
  EXPECT_EQ(h.above, 1u);
  EXPECT_THROW(count_histogram(v, 0.2, 0.2, 2), std::invalid_argument);
  EXPECT_THROW(count_histogram(v, 0.0, 0.2, 0), std::invalid_argument);
}

int bar_height(const Image& im, int x) {
  int n = 0;
  for (int y = 0; y < im.height(); ++y) n += im.at(x, y) == Rgb{70, 110, 190};
  return n;
}

TEST(Histogram, BarsAreProportionalToTheirShare) {
  std::vector<float> v(300, 0.25f);
  v.insert(v.end(), 100, 0.75f);
  HistogramParams p;
  p.lo = 0;
  p.hi = 1;
  p.bins = 2;
  p.markers = {{0.5, Rgb{200, 0, 0}, "mean 0.5"}};
  const Image im = draw_histogram(v, p);
  EXPECT_EQ(im.width(), 800);
  const int left = bar_height(im, 56 + 100);
  const int right = bar_height(im, 56 + 600);
  ASSERT_GT(right, 0);
  EXPECT_NEAR(double(left) / right, 3.0, 0.05);
  p.width_px = 100;
  EXPECT_THROW(draw_histogram(v, p), std::invalid_argument);
}

}  // namespace
}  // namespace armap::render
