#include "map_pictures.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "armap/io/png.hpp"
#include "armap/render/histogram_chart.hpp"
#include "armap/render/top_view.hpp"

namespace armap::tools {
namespace {

void write(const std::string& path, const render::Image& im) {
  io::write_png(path, im.width(), im.height(), im.pixels());
}

std::string mm_label(const char* what, double m) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%s %.1f mm", what, m * 1000);
  return buf;
}

}  // namespace

MapPicturePaths write_map_pictures(const std::string& dir, std::span<const Eigen::Vector3f> estimate,
                                   const eval::MapAccuracy& a, double ignore_above_m) {
  MapPicturePaths paths{(std::filesystem::path(dir) / "error_topview.png").string(),
                        (std::filesystem::path(dir) / "error_histogram.png").string()};
  render::TopViewParams p;
  p.legend = true;
  render::TopView view(estimate, p);
  // An ignored point (no ground truth within reach) is drawn at the top of the scale and counted
  // in the histogram's overflow bar: it is a wrong point, and the worst colour is where the eye
  // should go.
  std::vector<float> shown(a.error_m);
  for (float& e : shown) {
    if (std::isinf(e)) e = static_cast<float>(2 * ignore_above_m);
  }
  view.draw_points_by_value(estimate, shown, {0.0, ignore_above_m}, render::ColourMap::kError);
  view.draw_scale_bar();
  view.draw_legend({0.0, ignore_above_m}, render::ColourMap::kError, "error m");
  write(paths.topview, view.image());

  render::HistogramParams h;
  h.lo = 0;
  h.hi = ignore_above_m;
  h.bins = 100;  // 2 mm bars at the 0.2 m default: a 1-2 cm error spreads over several
  h.x_unit = "error m";
  h.markers = {{a.stats.mean_m, render::Rgb{200, 0, 0}, mm_label("mean", a.stats.mean_m)},
               {a.stats.median_m, render::Rgb{0, 130, 0}, mm_label("median", a.stats.median_m)}};
  write(paths.histogram, render::draw_histogram(shown, h));
  return paths;
}

}  // namespace armap::tools
