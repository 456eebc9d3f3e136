// TopView: the frame fits the extent, each point lands on its pixel, the reductions and the clip
// do what the header says, and the decorations stay inside the picture.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "armap/render/raster.hpp"
#include "armap/render/top_view.hpp"

namespace armap::render {
namespace {

TEST(TopView, FitsTheLongerSideAndPutsNorthUp) {
  const std::vector<Eigen::Vector3f> extent = {{0, 0, 0}, {10, 5, 0}};
  TopViewParams p;
  p.max_side_px = 1001;
  p.margin_px = 10;
  const TopView view(extent, p);
  EXPECT_DOUBLE_EQ(view.metres_per_pixel(), 0.01);
  EXPECT_EQ(view.image().width(), 1001 + 20);
  EXPECT_EQ(view.image().height(), 501 + 20);
  EXPECT_EQ(view.to_pixel(0, 0), Eigen::Vector2i(10, 510));  // origin bottom left
  EXPECT_EQ(view.to_pixel(10, 5), Eigen::Vector2i(1010, 10));
}

TEST(TopView, TheHighestPointBelowTheClipColoursItsPixel) {
  std::vector<Eigen::Vector3f> pts = {{0, 0, 0}, {1, 1, 0}, {0.5, 0.5, 0.0}, {0.5, 0.5, 1.0}, {0.5, 0.5, 5.0}};
  TopViewParams p;
  p.max_side_px = 101;
  p.margin_px = 0;
  p.clip_above_z = 2.0f;
  TopView view(pts, p);
  const ValueRange r = view.draw_points_by_height(pts);
  EXPECT_FLOAT_EQ(r.lo, 0.0);
  EXPECT_FLOAT_EQ(r.hi, 1.0);
  const Eigen::Vector2i mid = view.to_pixel(0.5, 0.5);
  EXPECT_EQ(view.image().at(mid.x(), mid.y()), colour_at(ColourMap::kViridis, 1.0));  // z = 1, not 0, not the clipped 5
  const Eigen::Vector2i corner = view.to_pixel(0, 0);
  EXPECT_EQ(view.image().at(corner.x(), corner.y()), colour_at(ColourMap::kViridis, 0.0));
  EXPECT_EQ(view.image().at(50, 10), kWhite);  // no point there
}

TEST(TopView, ValuesShowTheWorstPointOfAPixel) {
  std::vector<Eigen::Vector3f> pts = {{0, 0, 0}, {2, 2, 0}, {1, 1, 0}, {1, 1, 3}};
  std::vector<float> err = {0.0f, 0.0f, 0.2f, 0.01f};
  TopView view(pts);
  view.draw_points_by_value(pts, err, {0.0, 0.2});
  const Eigen::Vector2i px = view.to_pixel(1, 1);
  EXPECT_EQ(view.image().at(px.x(), px.y()), colour_at(ColourMap::kError, 1.0));
  std::vector<float> short_values = {0.0f};
  EXPECT_THROW(view.draw_points_by_value(pts, short_values, {0, 1}), std::invalid_argument);
}

TEST(TopView, TrajectoryAndLoopEdgesAreDrawnWhereThePosesAre) {
  std::vector<Eigen::Vector3f> extent = {{0, 0, 0}, {20, 10, 0}};
  TopView view(extent);
  std::vector<Eigen::Vector3d> path = {{1, 1, 0}, {19, 1, 0}, {19, 9, 0}};
  view.draw_polyline(path, kBlack);
  view.draw_segment({2, 8, 0}, {18, 2, 0}, Rgb{255, 0, 0});
  const Eigen::Vector2i on_path = view.to_pixel(10, 1);
  EXPECT_EQ(view.image().at(on_path.x(), on_path.y()), kBlack);
  const Eigen::Vector2i on_edge = view.to_pixel(10, 5);
  EXPECT_EQ(view.image().at(on_edge.x(), on_edge.y()), (Rgb{255, 0, 0}));
}

TEST(TopView, ScaleBarAndLegendStayInsideThePicture) {
  std::vector<Eigen::Vector3f> extent = {{0, 0, 0}, {40, 0.5, 0}};  // a flat corridor
  TopViewParams p;
  p.legend = true;
  TopView view(extent, p);
  EXPECT_GE(view.image().height(), 200);
  view.draw_scale_bar();
  view.draw_legend({0.0, 0.2}, ColourMap::kError, "error m");
  // The legend bar's top is the map's hi colour, its bottom the lo colour.
  bool saw_hi = false, saw_lo = false;
  for (int y = 0; y < view.image().height(); ++y) {
    for (int x = view.image().width() - 120; x < view.image().width(); ++x) {
      saw_hi |= view.image().at(x, y) == colour_at(ColourMap::kError, 1.0);
      saw_lo |= view.image().at(x, y) == colour_at(ColourMap::kError, 0.0);
    }
  }
  EXPECT_TRUE(saw_hi);
  EXPECT_TRUE(saw_lo);
  TopView no_legend(extent);
  EXPECT_THROW(no_legend.draw_legend({0, 1}, ColourMap::kError, "m"), std::logic_error);
}

TEST(TopView, RefusesAnExtentWithoutFinitePoints) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<Eigen::Vector3f> none;
  std::vector<Eigen::Vector3f> nans = {{nan, 0, 0}};
  EXPECT_THROW(TopView{none}, std::invalid_argument);
  EXPECT_THROW(TopView{nans}, std::invalid_argument);
  std::vector<Eigen::Vector3f> one = {{3, 4, 5}};
  EXPECT_NO_THROW(TopView{one});  // a single point still frames a picture
}

TEST(NiceStep, IsOneTwoOrFiveTimesAPowerOfTen) {
  EXPECT_DOUBLE_EQ(nice_step_below(7.3), 5.0);
  EXPECT_DOUBLE_EQ(nice_step_below(0.26), 0.2);
  EXPECT_DOUBLE_EQ(nice_step_below(1.0), 1.0);
  EXPECT_DOUBLE_EQ(nice_step_below(19.0), 10.0);
  EXPECT_THROW(nice_step_below(0.0), std::invalid_argument);
}

}  // namespace
}  // namespace armap::render
