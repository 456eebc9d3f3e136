// A histogram as a bar chart: the evaluator's distribution of per-point errors.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "armap/render/image.hpp"

namespace armap::render {

struct HistogramMarker {
  double value = 0;  // on the x axis
  Rgb colour;
  std::string label;  // drawn at the top of the line; built-in font characters only
};

struct HistogramParams {
  double lo = 0, hi = 1;  // x range; values outside are counted in an overflow bar at either end
  int bins = 50;
  int width_px = 800, height_px = 400;
  std::string x_unit = "m";
  std::vector<HistogramMarker> markers;  // vertical lines, e.g. mean, median, the ignore threshold
};

struct Histogram {
  std::vector<std::size_t> counts;  // params.bins entries
  std::size_t below = 0, above = 0;  // outside [lo, hi)
  std::size_t total = 0;             // finite values
};

// Counts finite values into bins of [lo, hi); hi itself goes into the last bin.
// std::invalid_argument for bins < 1 or hi <= lo.
Histogram count_histogram(std::span<const float> values, double lo, double hi, int bins);

// Bars of the share of values per bin (y axis in %, so charts of runs of different sizes compare),
// the overflow as a darker bar past hi, axes with ticks, the markers. std::invalid_argument for
// parameters count_histogram refuses or a picture smaller than 200 x 120.
Image draw_histogram(std::span<const float> values, const HistogramParams& params);

}  // namespace armap::render
