#include "armap/render/histogram_chart.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "armap/render/raster.hpp"
#include "armap/render/top_view.hpp"

namespace armap::render {
namespace {

constexpr Rgb kBar{70, 110, 190};
constexpr Rgb kOverflowBar{150, 40, 40};

std::string tick_label(double v, double step) {
  const int decimals = step >= 1 ? 0 : step >= 0.1 ? 1 : step >= 0.01 ? 2 : 3;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace

Histogram count_histogram(std::span<const float> values, double lo, double hi, int bins) {
  if (bins < 1 || bins > 10000) throw std::invalid_argument("histogram: bins must be 1..10000");
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) {
    throw std::invalid_argument("histogram: the range must be finite with hi > lo");
  }
  Histogram h;
  h.counts.assign(static_cast<std::size_t>(bins), 0);
  const double width = (hi - lo) / bins;
  for (float f : values) {
    if (!std::isfinite(f)) continue;
    const double v = f;
    ++h.total;
    if (v < lo) {
      ++h.below;
    } else if (v > hi) {
      ++h.above;
    } else {
      const auto bin = std::min(static_cast<std::size_t>((v - lo) / width), h.counts.size() - 1);
      ++h.counts[bin];
    }
  }
  return h;
}

Image draw_histogram(std::span<const float> values, const HistogramParams& p) {
  if (p.width_px < 200 || p.height_px < 120) throw std::invalid_argument("histogram: picture smaller than 200 x 120");
  const Histogram h = count_histogram(values, p.lo, p.hi, p.bins);
  Image image(p.width_px, p.height_px);
  // Plot area: room on the left for the % labels, below for the x ticks, right for the overflow bar.
  const int left = 56, right = p.width_px - 40, top = 24, bottom = p.height_px - 36;
  const int plot_w = right - left;
  const int plot_h = bottom - top;
  std::size_t peak = std::max(h.below, h.above);
  for (std::size_t c : h.counts) peak = std::max(peak, c);
  const double total = std::max<double>(1.0, double(h.total));
  const double peak_pct = std::max(1e-9, 100.0 * double(peak) / total);
  const double y_step = nice_step_below(peak_pct / 3.0 > 0 ? peak_pct / 3.0 : 1.0);
  const double y_max = std::ceil(peak_pct / y_step) * y_step;
  const auto y_of = [&](double pct) { return bottom - static_cast<int>(std::lround(pct / y_max * plot_h)); };
  const auto x_of = [&](double v) { return left + static_cast<int>(std::lround((v - p.lo) / (p.hi - p.lo) * plot_w)); };

  for (double pct = y_step; pct <= y_max + 1e-9; pct += y_step) {
    const int y = y_of(pct);
    draw_line(image, left, y, right, y, kLightGrey);
    const std::string label = tick_label(pct, y_step) + "%";
    draw_text(image, left - 6 - text_width(label), y - 5, label, kBlack);
  }
  for (std::size_t i = 0; i < h.counts.size(); ++i) {
    if (h.counts[i] == 0) continue;
    const int x0 = x_of(p.lo + (p.hi - p.lo) * double(i) / p.bins);
    const int x1 = std::max(x0, x_of(p.lo + (p.hi - p.lo) * double(i + 1) / p.bins) - 1);
    image.fill_rect(x0, y_of(100.0 * double(h.counts[i]) / total), x1, bottom - 1, kBar);
  }
  if (h.above > 0) image.fill_rect(right + 6, y_of(100.0 * double(h.above) / total), right + 20, bottom - 1, kOverflowBar);
  if (h.below > 0) image.fill_rect(left - 20, y_of(100.0 * double(h.below) / total), left - 6, bottom - 1, kOverflowBar);

  draw_line(image, left, bottom, right, bottom, kBlack);
  draw_line(image, left, top, left, bottom, kBlack);
  const double x_step = nice_step_below((p.hi - p.lo) / 4.0);
  for (double v = std::ceil(p.lo / x_step) * x_step; v <= p.hi + 1e-9 * x_step; v += x_step) {
    const int x = x_of(v);
    draw_line(image, x, bottom, x, bottom + 4, kBlack);
    const std::string label = tick_label(v, x_step);
    draw_text(image, x - text_width(label) / 2, bottom + 8, label, kBlack);
  }
  draw_text(image, right - text_width(p.x_unit), bottom + 22, p.x_unit, kBlack);
  // Marker labels stacked one line apart inside the plot, so neighbouring markers stay readable.
  int label_y = top + 4;
  for (const HistogramMarker& m : p.markers) {
    if (!std::isfinite(m.value)) continue;
    const int x = std::clamp(x_of(m.value), left, right);
    for (int y = top; y < bottom; y += 6) draw_line(image, x, y, x, std::min(y + 3, bottom), m.colour, 2);
    draw_text(image, std::min(x + 5, p.width_px - text_width(m.label) - 2), label_y, m.label, m.colour);
    label_y += 14;
  }
  return image;
}

}  // namespace armap::render
