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

// |n . view| below this is a grazing look: its side is not told (about 6 deg off the plane).
constexpr double kSideCosine = 0.1;

// The side of the plane (normal n) a view looks from: +1, -1, or 0 when grazing or unknown.
int side_of(const Eigen::Vector3d& n, const Eigen::Vector3f& view) {
  const double c = n.dot(view.cast<double>());
  return c > kSideCosine ? 1 : (c < -kSideCosine ? -1 : 0);
}

}  // namespace

FeatureMatcher::FeatureMatcher(const MatchParams& params) : params_(params) {
  if (params_.neighbours < 3 || params_.neighbours > 64) throw std::invalid_argument("neighbours in [3, 64]");
  if (!(params_.max_correspondence_m > 0.0f)) throw std::invalid_argument("max_correspondence_m > 0");
  if (!(params_.line_eigen_ratio >= 1.0)) throw std::invalid_argument("line_eigen_ratio >= 1");
  if (!(params_.plane_max_distance_m > 0.0)) throw std::invalid_argument("plane_max_distance_m > 0");
  neighbours_.resize(static_cast<std::size_t>(params_.neighbours));
  neighbour_views_.resize(static_cast<std::size_t>(params_.neighbours));
}

std::optional<Correspondence> FeatureMatcher::match(const FeatureMap& map, FeatureKind kind,
                                                    const Eigen::Vector3f& q_map, const Eigen::Vector3f* view) {
  if (kind == FeatureKind::kEdge) {
    // A line has no side: a pole or a door jamb is the same line from everywhere.
    const int n = map.nearest(kind, q_map, params_.neighbours, params_.max_correspondence_m, neighbours_.data());
    if (n < params_.neighbours) return std::nullopt;  // LOAM: all k neighbours or no match
    const auto line = fit_line(std::span<const Eigen::Vector3f>(neighbours_.data(), static_cast<std::size_t>(n)),
                               params_.line_eigen_ratio);
    if (!line) return std::nullopt;
    Correspondence c;
    c.point = line->point;
    c.axes[0] = perpendicular(line->direction);
    c.axes[1] = line->direction.cross(c.axes[0]);
    c.axis_count = 2;
    return c;
  }
  if (!params_.wall_sides) view = nullptr;
  // First the nearest points whatever side they were seen from (a facade passed by is seen from
  // ahead and from behind: opposite views, one side); where they straddle a thin wall and fit no
  // plane, again among the points seen from the feature's side only.
  auto c = match_plane(map, q_map, view, false);
  if (c || view == nullptr) return c;
  // The filtered search can only differ when one of the nearest was seen from the other side.
  bool opposed = false;
  for (int i = 0; i < last_found_; ++i) opposed |= neighbour_views_[static_cast<std::size_t>(i)].dot(*view) < 0.0f;
  return opposed ? match_plane(map, q_map, view, true) : c;
}

std::optional<Correspondence> FeatureMatcher::match_plane(const FeatureMap& map, const Eigen::Vector3f& q_map,
                                                          const Eigen::Vector3f* view, bool own_side_only) {
  const int n = map.nearest(FeatureKind::kPlanar, q_map, params_.neighbours, params_.max_correspondence_m,
                            neighbours_.data(), own_side_only ? view : nullptr, neighbour_views_.data());
  last_found_ = n;
  if (n < params_.neighbours) return std::nullopt;  // LOAM: all k neighbours or no match
  const auto plane = fit_plane(std::span<const Eigen::Vector3f>(neighbours_.data(), static_cast<std::size_t>(n)),
                               params_.plane_max_distance_m);
  if (!plane) return std::nullopt;
  if (view != nullptr) {
    // Every neighbour seen from one side of the plane, and the feature from that side too: the far
    // face of a 15 cm wall is 15 cm from the near one and must not pull the pose across.
    const int own = side_of(plane->normal, *view);
    int seen = 0;
    for (int i = 0; i < n; ++i) {
      const int s = side_of(plane->normal, neighbour_views_[static_cast<std::size_t>(i)]);
      if (s == 0) continue;
      if (seen != 0 && s != seen) return std::nullopt;
      seen = s;
    }
    if (own != 0 && seen != 0 && own != seen) return std::nullopt;
  }
  Correspondence c;
  c.point = plane->point;
  c.axes[0] = plane->normal;
  c.axes[1] = Eigen::Vector3d::Zero();  // unused: one axis
  c.axis_count = 1;
  return c;
}

}  // namespace armap::registration
