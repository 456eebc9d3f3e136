// The operator's overview of where the scan has been: a top view (x right, y up) of the map
// points seen so far and the walked trajectory, fitted into a character grid. Points are kept
// as occupied 0.25 m cells, so a long walk costs memory per square metre covered, not per point.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <unordered_set>
#include <vector>

namespace armap::tools::pad {

class CoverageSketch {
 public:
  static constexpr double kCellM = 0.25;

  // Map points as x y z triplets (a MapPreview's xyz); z is ignored. Non-finite values are skipped.
  void add_points(std::span<const float> xyz);
  void add_position(double x, double y);

  // rows lines of cols characters: '#' map, '.' trajectory, '@' the latest position, ' ' nothing
  // seen. One scale for both axes, with a character taken as twice as tall as it is wide; empty
  // lines when nothing has been seen.
  std::vector<std::string> render(int cols, int rows) const;

  std::size_t cells() const { return cells_.size(); }

 private:
  struct Bounds {
    std::int32_t min_x, max_x, min_y, max_y;  // in cells
  };
  void grow(std::int32_t cx, std::int32_t cy);

  std::unordered_set<std::uint64_t> cells_;     // map cells, (cx, cy) packed
  std::vector<std::pair<std::int32_t, std::int32_t>> trajectory_;  // cells, in order, repeats dropped
  std::optional<Bounds> bounds_;
};

}  // namespace armap::tools::pad
