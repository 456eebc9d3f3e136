// The evaluator's two pictures of a map: error_topview.png (the map from above, each pixel the
// largest error of its points, 0..ignore_above_m in colour) and error_histogram.png.
#pragma once

#include <span>
#include <string>

#include <Eigen/Core>

#include "armap/eval/map_accuracy.hpp"

namespace armap::tools {

// Writes DIR/error_topview.png and DIR/error_histogram.png; returns their paths as JSON members.
struct MapPicturePaths {
  std::string topview, histogram;
};
MapPicturePaths write_map_pictures(const std::string& dir, std::span<const Eigen::Vector3f> estimate,
                                   const eval::MapAccuracy& accuracy, double ignore_above_m);

}  // namespace armap::tools
