#include "armap/mapping/top_view_picture.hpp"

#include <algorithm>
#include <limits>
#include <vector>

#include "armap/render/top_view.hpp"

namespace armap::mapping {

render::Image top_view_picture(std::span<const Eigen::Vector3f> map, std::span<const Eigen::Vector3d> walk,
                               std::span<const std::pair<Eigen::Vector3d, Eigen::Vector3d>> loops,
                               const TopViewPictureParams& params) {
  std::vector<Eigen::Vector3f> extent(map.begin(), map.end());
  double top = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& p : walk) {
    extent.push_back(p.cast<float>());
    top = std::max(top, p.z());
  }
  render::TopViewParams view_params;
  view_params.max_side_px = params.max_side_px;
  view_params.legend = true;
  if (!walk.empty()) view_params.clip_above_z = static_cast<float>(top + params.clip_above_walk_m);
  render::TopView view(extent, view_params);
  const render::ValueRange range = view.draw_points_by_height(map);
  std::vector<Eigen::Vector3d> path(walk.begin(), walk.end());
  view.draw_polyline(path, render::kBlack, 2);
  for (const auto& [a, b] : loops) view.draw_segment(a, b, {220, 0, 0}, 2);
  view.draw_scale_bar();
  view.draw_legend(range, render::ColourMap::kViridis, "z m");
  return view.image();
}

}  // namespace armap::mapping
