#include "coverage_sketch.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace armap::tools::pad {

namespace {

// Cell index of a coordinate; nullopt for NaN, infinities and coordinates beyond ±500 km (a
// broken sample must not make the sketch one cell wide).
std::optional<std::int32_t> cell_of(double v) {
  if (!std::isfinite(v) || std::abs(v) > 5e5) return std::nullopt;
  return static_cast<std::int32_t>(std::floor(v / CoverageSketch::kCellM));
}

std::uint64_t pack(std::int32_t cx, std::int32_t cy) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(cx)) << 32U) | static_cast<std::uint32_t>(cy);
}

std::pair<std::int32_t, std::int32_t> unpack(std::uint64_t key) {
  return {static_cast<std::int32_t>(static_cast<std::uint32_t>(key >> 32U)),
          static_cast<std::int32_t>(static_cast<std::uint32_t>(key & 0xFFFFFFFFU))};
}

}  // namespace

void CoverageSketch::grow(std::int32_t cx, std::int32_t cy) {
  if (!bounds_) {
    bounds_ = Bounds{cx, cx, cy, cy};
    return;
  }
  bounds_->min_x = std::min(bounds_->min_x, cx);
  bounds_->max_x = std::max(bounds_->max_x, cx);
  bounds_->min_y = std::min(bounds_->min_y, cy);
  bounds_->max_y = std::max(bounds_->max_y, cy);
}

void CoverageSketch::add_points(std::span<const float> xyz) {
  for (std::size_t i = 0; i + 2 < xyz.size(); i += 3) {
    const auto cx = cell_of(xyz[i]);
    const auto cy = cell_of(xyz[i + 1]);
    if (!cx || !cy) continue;
    if (cells_.insert(pack(*cx, *cy)).second) grow(*cx, *cy);
  }
}

void CoverageSketch::add_position(double x, double y) {
  const auto cx = cell_of(x);
  const auto cy = cell_of(y);
  if (!cx || !cy) return;
  if (!trajectory_.empty() && trajectory_.back() == std::pair{*cx, *cy}) return;
  trajectory_.emplace_back(*cx, *cy);
  grow(*cx, *cy);
}

std::vector<std::string> CoverageSketch::render(int cols, int rows) const {
  std::vector<std::string> lines(static_cast<std::size_t>(std::max(rows, 0)),
                                 std::string(static_cast<std::size_t>(std::max(cols, 0)), ' '));
  if (!bounds_ || cols <= 0 || rows <= 0) return lines;
  const double width = bounds_->max_x - bounds_->min_x + 1;   // cells
  const double height = bounds_->max_y - bounds_->min_y + 1;
  // Cells per character row; a column is half as much. The larger of the two fits decides.
  const double per_row = std::max({height / rows, 2.0 * width / cols, 1e-9});
  const double per_col = per_row / 2.0;
  // Centre the drawing in the grid.
  const double x0 = bounds_->min_x - (cols * per_col - width) / 2.0;
  const double y0 = bounds_->min_y - (rows * per_row - height) / 2.0;
  auto put = [&](std::int32_t cx, std::int32_t cy, char c) {
    const auto col = static_cast<long long>(std::floor((cx + 0.5 - x0) / per_col));
    const auto row_from_bottom = static_cast<long long>(std::floor((cy + 0.5 - y0) / per_row));
    if (col < 0 || col >= cols || row_from_bottom < 0 || row_from_bottom >= rows) return;
    lines[static_cast<std::size_t>(rows - 1 - row_from_bottom)][static_cast<std::size_t>(col)] = c;
  };
  for (const std::uint64_t key : cells_) {
    const auto [cx, cy] = unpack(key);
    put(cx, cy, '#');
  }
  for (const auto& [cx, cy] : trajectory_) put(cx, cy, '.');
  if (!trajectory_.empty()) put(trajectory_.back().first, trajectory_.back().second, '@');
  return lines;
}

}  // namespace armap::tools::pad
