#include "armap/render/top_view.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "armap/render/raster.hpp"

namespace armap::render {
namespace {

constexpr int kLegendStripPx = 120;
constexpr int kMinHeightWithLegendPx = 240;  // room for the bar and its labels on a flat map
constexpr float kEmpty = -std::numeric_limits<float>::infinity();

struct Bounds {
  double min_x = std::numeric_limits<double>::infinity(), min_y = min_x;
  double max_x = -min_x, max_y = -min_x;
};

Bounds bounds_of(std::span<const Eigen::Vector3f> points) {
  Bounds b;
  for (const Eigen::Vector3f& p : points) {
    if (!p.allFinite()) continue;
    b.min_x = std::min(b.min_x, double(p.x()));
    b.max_x = std::max(b.max_x, double(p.x()));
    b.min_y = std::min(b.min_y, double(p.y()));
    b.max_y = std::max(b.max_y, double(p.y()));
  }
  return b;
}

std::string format_value(double v, double span) {
  // Enough decimals to tell lo, mid and hi apart at this span.
  const int decimals = span >= 10 ? 0 : span >= 1 ? 1 : span >= 0.1 ? 2 : 3;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace

double nice_step_below(double limit) {
  if (!(limit > 0) || !std::isfinite(limit)) throw std::invalid_argument("nice_step_below: limit must be > 0");
  const double decade = std::pow(10.0, std::floor(std::log10(limit)));
  for (double f : {5.0, 2.0, 1.0}) {
    if (f * decade <= limit * (1 + 1e-12)) return f * decade;
  }
  return decade;
}

TopView::TopView(std::span<const Eigen::Vector3f> extent, const TopViewParams& params)
    : params_(params), image_(1, 1) {
  if (params.max_side_px < 16 || params.max_side_px > 10000 || params.margin_px < 0 || params.margin_px > 1000) {
    throw std::invalid_argument("top view: max_side_px must be 16..10000 and margin_px 0..1000");
  }
  const Bounds b = bounds_of(extent);
  if (!(b.max_x >= b.min_x)) throw std::invalid_argument("top view: no finite point to frame");
  const double span = std::max(b.max_x - b.min_x, b.max_y - b.min_y);
  // A single point or a line still gets a picture, at 1 cm per pixel.
  m_per_px_ = span > 0 ? span / (params.max_side_px - 1) : 0.01;
  map_w_ = static_cast<int>(std::floor((b.max_x - b.min_x) / m_per_px_)) + 1;
  map_h_ = static_cast<int>(std::floor((b.max_y - b.min_y) / m_per_px_)) + 1;
  min_x_ = b.min_x;
  max_y_ = b.max_y;
  const int width = map_w_ + 2 * params.margin_px + (params.legend ? kLegendStripPx : 0);
  int height = map_h_ + 2 * params.margin_px;
  if (params.legend) height = std::max(height, kMinHeightWithLegendPx);
  image_ = Image(width, height);
}

Eigen::Vector2i TopView::to_pixel(double x, double y) const {
  return {params_.margin_px + static_cast<int>(std::floor((x - min_x_) / m_per_px_ + 0.5)),
          params_.margin_px + static_cast<int>(std::floor((max_y_ - y) / m_per_px_ + 0.5))};
}

template <typename Reduce>
std::vector<float> TopView::rasterise(std::span<const Eigen::Vector3f> points, std::span<const float> values,
                                      Reduce better) {
  std::vector<float> cells(static_cast<std::size_t>(map_w_) * map_h_, kEmpty);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f& p = points[i];
    const float v = values.empty() ? p.z() : values[i];
    if (!p.allFinite() || !std::isfinite(v) || p.z() > params_.clip_above_z) continue;
    const Eigen::Vector2i px = to_pixel(p.x(), p.y()) - Eigen::Vector2i::Constant(params_.margin_px);
    if (px.x() < 0 || px.y() < 0 || px.x() >= map_w_ || px.y() >= map_h_) continue;
    float& cell = cells[static_cast<std::size_t>(px.y()) * map_w_ + px.x()];
    if (cell == kEmpty || better(v, cell)) cell = v;
  }
  return cells;
}

void TopView::paint(const std::vector<float>& cells, ValueRange range, ColourMap map) {
  for (int y = 0; y < map_h_; ++y) {
    for (int x = 0; x < map_w_; ++x) {
      const float v = cells[static_cast<std::size_t>(y) * map_w_ + x];
      if (v == kEmpty) continue;
      image_.set(x + params_.margin_px, y + params_.margin_px, colour_at(map, normalise(v, range.lo, range.hi)));
    }
  }
}

ValueRange TopView::draw_points_by_height(std::span<const Eigen::Vector3f> points, ColourMap map) {
  const std::vector<float> cells = rasterise(points, {}, [](float a, float b) { return a > b; });
  std::vector<float> heights;
  for (float v : cells) {
    if (v != kEmpty) heights.push_back(v);
  }
  ValueRange range;
  if (!heights.empty()) {
    const auto quantile = [&](double q) {
      auto it = heights.begin() + static_cast<std::ptrdiff_t>(std::lround(q * double(heights.size() - 1)));
      std::nth_element(heights.begin(), it, heights.end());
      return double(*it);
    };
    range = {quantile(0.01), quantile(0.99)};
  }
  paint(cells, range, map);
  return range;
}

void TopView::draw_points_by_value(std::span<const Eigen::Vector3f> points, std::span<const float> values,
                                   ValueRange range, ColourMap map) {
  if (points.size() != values.size()) {
    throw std::invalid_argument("top view: " + std::to_string(values.size()) + " values for " +
                                std::to_string(points.size()) + " points");
  }
  paint(rasterise(points, values, [](float a, float b) { return a > b; }), range, map);
}

void TopView::draw_polyline(std::span<const Eigen::Vector3d> path, Rgb c, int width_px) {
  for (std::size_t i = 1; i < path.size(); ++i) draw_segment(path[i - 1], path[i], c, width_px);
  if (path.size() == 1) draw_segment(path[0], path[0], c, width_px);
}

void TopView::draw_segment(const Eigen::Vector3d& a, const Eigen::Vector3d& b, Rgb c, int width_px) {
  if (!a.allFinite() || !b.allFinite()) return;
  const Eigen::Vector2i pa = to_pixel(a.x(), a.y());
  const Eigen::Vector2i pb = to_pixel(b.x(), b.y());
  draw_line(image_, pa.x(), pa.y(), pb.x(), pb.y(), c, width_px);
}

void TopView::draw_scale_bar() {
  const double length_m = nice_step_below(std::max(map_w_, 8) / 4.0 * m_per_px_);
  const int length_px = std::max(1, static_cast<int>(std::lround(length_m / m_per_px_)));
  char label[32];
  if (length_m >= 1) {
    std::snprintf(label, sizeof label, "%g m", length_m);
  } else {
    std::snprintf(label, sizeof label, "%g cm", length_m * 100);
  }
  const int x0 = params_.margin_px + 8;
  const int y_bar = params_.margin_px + map_h_ - 8;
  const int box_w = std::max(length_px, text_width(label)) + 8;
  image_.fill_rect(x0 - 4, y_bar - 20, x0 + box_w - 4, y_bar + 5, kWhite);
  image_.fill_rect(x0, y_bar - 1, x0 + length_px, y_bar + 1, kBlack);
  image_.fill_rect(x0, y_bar - 5, x0 + 1, y_bar + 1, kBlack);
  image_.fill_rect(x0 + length_px - 1, y_bar - 5, x0 + length_px, y_bar + 1, kBlack);
  draw_text(image_, x0, y_bar - 17, label, kBlack);
}

void TopView::draw_legend(ValueRange range, ColourMap map, std::string_view unit) {
  if (!params_.legend) throw std::logic_error("top view: draw_legend needs TopViewParams::legend");
  const int x0 = image_.width() - kLegendStripPx + 12;
  const int top = params_.margin_px + 20;
  const int bottom = std::max(top + 40, std::min(image_.height() - params_.margin_px - 10, top + 400));
  for (int y = top; y <= bottom; ++y) {
    const double t = double(bottom - y) / double(bottom - top);
    image_.fill_rect(x0, y, x0 + 18, y, colour_at(map, t));
  }
  const double span = range.hi - range.lo;
  const int tx = x0 + 24;
  draw_text(image_, tx, top - 4, format_value(range.hi, span), kBlack);
  draw_text(image_, tx, (top + bottom) / 2 - 4, format_value((range.lo + range.hi) / 2, span), kBlack);
  draw_text(image_, tx, bottom - 4, format_value(range.lo, span), kBlack);
  draw_text(image_, x0, params_.margin_px, unit, kBlack);
}

}  // namespace armap::render
