// The plane of paper eq. 6: fitted to a source point's nearest neighbours in the target submap and
// rejected when any of them lies farther than a threshold from it, so only flat neighbourhoods pull.
#pragma once

#include <optional>
#include <span>

#include <Eigen/Core>

namespace armap::global_opt {

struct Plane {
  Eigen::Vector3d normal;    // unit
  Eigen::Vector3d centroid;  // a point on it
  double distance(const Eigen::Vector3d& p) const { return normal.dot(p - centroid); }
};

// Least-squares plane through `points` (the smallest eigenvector of their scatter); empty when there
// are fewer than 3, when they are degenerate (on a line) or when any is more than max_offset_m off it.
std::optional<Plane> fit_plane(std::span<const Eigen::Vector3f> points, double max_offset_m);

}  // namespace armap::global_opt
