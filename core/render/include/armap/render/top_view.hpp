// The map seen from straight above (orthographic), the picture a mapping engineer looks at first:
// points coloured by height or by a per-point value (the evaluator's error), the trajectory as a
// polyline, loop edges as segments, a scale bar and a colour legend. x points right, y up.
#pragma once

#include <limits>
#include <span>
#include <string_view>

#include <Eigen/Core>

#include "armap/render/colour_map.hpp"
#include "armap/render/image.hpp"

namespace armap::render {

struct TopViewParams {
  // Longer side of the map area in pixels; metres per pixel follow from the extent. 1600 px keeps a
  // 60 m floor at 4 cm per pixel, near the maps' 5 cm voxels, in a PNG of a few hundred kB.
  int max_side_px = 1600;
  int margin_px = 16;
  // Points above this height are not drawn: from above, a ceiling hides the whole floor plan.
  float clip_above_z = std::numeric_limits<float>::infinity();
  // Reserve a strip on the right for draw_legend.
  bool legend = false;
};

struct ValueRange {
  double lo = 0, hi = 1;
};

class TopView {
 public:
  // Frames the x-y bounds of the finite points of `extent` (the map, plus the trajectory if it can
  // leave the map). std::invalid_argument when it has no finite point or params are out of range.
  explicit TopView(std::span<const Eigen::Vector3f> extent, const TopViewParams& params = {});

  double metres_per_pixel() const { return m_per_px_; }
  // The pixel of map coordinates (x, y); may lie outside the image.
  Eigen::Vector2i to_pixel(double x, double y) const;

  // Each pixel shows its highest point below the clip, coloured over the 1st..99th percentile of
  // those heights (a stray point does not flatten the colours). Returns that range for the legend.
  ValueRange draw_points_by_height(std::span<const Eigen::Vector3f> points, ColourMap map = ColourMap::kViridis);
  // Each pixel shows the largest value of its points over `range`: a bad spot is not hidden under
  // good points above or below it. Non-finite values are skipped. std::invalid_argument when the
  // spans differ in length.
  void draw_points_by_value(std::span<const Eigen::Vector3f> points, std::span<const float> values, ValueRange range,
                            ColourMap map = ColourMap::kError);
  void draw_polyline(std::span<const Eigen::Vector3d> path, Rgb c, int width_px = 2);
  void draw_segment(const Eigen::Vector3d& a, const Eigen::Vector3d& b, Rgb c, int width_px = 2);
  // A 1/2/5 x 10^k m bar, at most a quarter of the map width, bottom left, labelled.
  void draw_scale_bar();
  // A vertical colour bar in the legend strip labelled lo, middle, hi and the unit.
  // std::logic_error without params.legend.
  void draw_legend(ValueRange range, ColourMap map, std::string_view unit);

  const Image& image() const { return image_; }

 private:
  template <typename Reduce>
  std::vector<float> rasterise(std::span<const Eigen::Vector3f> points, std::span<const float> values, Reduce better);
  void paint(const std::vector<float>& cells, ValueRange range, ColourMap map);

  TopViewParams params_;
  double min_x_ = 0, max_y_ = 0, m_per_px_ = 1;
  int map_w_ = 1, map_h_ = 1;  // map area in pixels, inside the margins
  Image image_;
};

// The 1/2/5 x 10^k value not above `limit` (> 0): scale bar lengths and chart ticks.
double nice_step_below(double limit);

}  // namespace armap::render
