#include "surface_visibility.hpp"

#include <algorithm>
#include <cmath>

namespace armap::sim {
namespace {

bool inside(const Occluder& o, const Eigen::Vector3d& q) {
  constexpr double eps = 1e-6;
  if (q.z() <= o.z_min + eps || q.z() >= o.z_max - eps) return false;
  switch (o.kind) {
    case Occluder::Kind::prism:
      for (const auto& h : o.half_planes)
        if (h.x() * q.x() + h.y() * q.y() >= h.z() - eps) return false;
      return true;
    case Occluder::Kind::cylinder:
      return (q.head<2>() - o.centre.head<2>()).squaredNorm() < o.radii.x() * o.radii.x();
    case Occluder::Kind::ellipsoid:
      return (q - o.centre).cwiseQuotient(o.radii).squaredNorm() < 1.0;
  }
  return false;
}

}  // namespace

SurfaceVisibility::SurfaceVisibility(const Scene& scene) : scene_(scene), max_up_face_z_m_(scene.base_height_m + 0.5) {
  if (scene.occluders.empty()) return;
  Eigen::Vector2d lo = scene.occluders.front().xy_min, hi = scene.occluders.front().xy_max;
  for (const auto& o : scene.occluders) {
    lo = lo.cwiseMin(o.xy_min);
    hi = hi.cwiseMax(o.xy_max);
  }
  grid_origin_ = lo;
  const Eigen::Vector2d extent = hi - lo;
  cell_m_ = std::max(1.0, std::sqrt(extent.x() * extent.y() / 200000.0));
  nx_ = static_cast<int>(std::floor(extent.x() / cell_m_)) + 1;
  ny_ = static_cast<int>(std::floor(extent.y() / cell_m_)) + 1;
  std::vector<std::vector<std::uint32_t>> cells(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_));
  for (std::size_t i = 0; i < scene.occluders.size(); ++i) {
    const auto& o = scene.occluders[i];
    const int x0 = static_cast<int>(std::floor((o.xy_min.x() - lo.x()) / cell_m_));
    const int x1 = static_cast<int>(std::floor((o.xy_max.x() - lo.x()) / cell_m_));
    const int y0 = static_cast<int>(std::floor((o.xy_min.y() - lo.y()) / cell_m_));
    const int y1 = static_cast<int>(std::floor((o.xy_max.y() - lo.y()) / cell_m_));
    for (int y = std::max(0, y0); y <= std::min(ny_ - 1, y1); ++y)
      for (int x = std::max(0, x0); x <= std::min(nx_ - 1, x1); ++x)
        cells[static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(x)].push_back(
            static_cast<std::uint32_t>(i));
  }
  cell_begin_.reserve(cells.size() + 1);
  cell_begin_.push_back(0);
  for (const auto& c : cells) {
    cell_items_.insert(cell_items_.end(), c.begin(), c.end());
    cell_begin_.push_back(static_cast<std::uint32_t>(cell_items_.size()));
  }
}

bool SurfaceVisibility::inside_solid(const Eigen::Vector3d& q) const {
  if (nx_ == 0) return false;
  const int x = static_cast<int>(std::floor((q.x() - grid_origin_.x()) / cell_m_));
  const int y = static_cast<int>(std::floor((q.y() - grid_origin_.y()) / cell_m_));
  if (x < 0 || y < 0 || x >= nx_ || y >= ny_) return false;
  const std::size_t c = static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(x);
  for (std::uint32_t k = cell_begin_[c]; k < cell_begin_[c + 1]; ++k)
    if (inside(scene_.occluders[cell_items_[k]], q)) return true;
  return false;
}

bool SurfaceVisibility::visible(const Eigen::Vector3d& p, const Eigen::Vector3d& n) const {
  const Eigen::Vector3d q = p + probe_offset_m * n;
  const auto inside = [&q](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    return (q.array() >= lo.array()).all() && (q.array() <= hi.array()).all();
  };
  bool in_interior = inside(scene_.interior_min, scene_.interior_max);
  for (const Scene::Box& b : scene_.interior_openings) in_interior = in_interior || inside(b.min, b.max);
  if (!in_interior) return false;
  if (n.z() > 0.5 && p.z() > max_up_face_z_m_) return false;
  return !inside_solid(q);
}

}  // namespace armap::sim
