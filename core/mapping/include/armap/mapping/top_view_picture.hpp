// topview.png: the map from above with the trajectory and the loop edges, the picture a mapping
// engineer looks at first (issue 10). Points above the walk's height plus clip_above_walk_m are
// left out (from above, the ceiling would hide the floor plan); heights coloured viridis with a
// legend; the walk in black; accepted loops as red segments between their submaps' positions.
#pragma once

#include <span>
#include <utility>

#include <Eigen/Core>

#include "armap/render/image.hpp"

namespace armap::mapping {

struct TopViewPictureParams {
  int max_side_px = 1600;
  double clip_above_walk_m = 0.5;  // base rides ~1.3 m above the floor; ceilings are 1.5-2 m above it
};

// map: the map's points; walk: every sweep's base position; loops: segment end points (map frame).
// std::invalid_argument when map and walk are both empty.
render::Image top_view_picture(std::span<const Eigen::Vector3f> map, std::span<const Eigen::Vector3d> walk,
                               std::span<const std::pair<Eigen::Vector3d, Eigen::Vector3d>> loops,
                               const TopViewPictureParams& params = {});

}  // namespace armap::mapping
