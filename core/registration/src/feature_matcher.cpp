#include "armap/registration/feature_matcher.hpp"

#include <cmath>
#include <span>
#include <stdexcept>

#include <Eigen/Geometry>

#include "armap/registration/local_geometry.hpp"

namespace armap::registration {
namespace {

// Any unit vector perpendicular to d (|d| = 1), chosen away from d's largest axis for conditioning.
Eigen::Vector3d perpendicular(const Eigen::Vector3d& d) {
  const Eigen::Vector3d other = std::abs(d.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return d.cross(other).normalized();
}

}  // namespace

FeatureMatcher::FeatureMatcher(const MatchParams& params) : params_(params) {
  if (params_.neighbours < 3 || params_.neighbours > 64) throw std::invalid_argument("neighbours in [3, 64]");
  if (!(params_.max_correspondence_m > 0.0f)) throw std::invalid_argument("max_correspondence_m > 0");
  if (!(params_.line_eigen_ratio >= 1.0)) throw std::invalid_argument("line_eigen_ratio >= 1");
  if (!(params_.plane_max_distance_m > 0.0)) throw std::invalid_argument("plane_max_distance_m > 0");
  neighbours_.resize(static_cast<std::size_t>(params_.neighbours));
}

std::optional<Correspondence> FeatureMatcher::match(const FeatureMap& map, FeatureKind kind,
                                                    const Eigen::Vector3f& q_map) {
  const int n = map.nearest(kind, q_map, params_.neighbours, params_.max_correspondence_m, neighbours_.data());
  if (n < params_.neighbours) return std::nullopt;  // LOAM: all k neighbours or no match
  const std::span<const Eigen::Vector3f> found(neighbours_.data(), static_cast<std::size_t>(n));
  Correspondence c;
  if (kind == FeatureKind::kEdge) {
    const auto line = fit_line(found, params_.line_eigen_ratio);
    if (!line) return std::nullopt;
    c.point = line->point;
    c.axes[0] = perpendicular(line->direction);
    c.axes[1] = line->direction.cross(c.axes[0]);
    c.axis_count = 2;
  } else {
    const auto plane = fit_plane(found, params_.plane_max_distance_m);
    if (!plane) return std::nullopt;
    c.point = plane->point;
    c.axes[0] = plane->normal;
    c.axis_count = 1;
  }
  return c;
}

}  // namespace armap::registration
