// The local shapes LOAM matches features against (Zhang & Singh 2014, sec. VI): a line through the
// nearest map edges, a plane through the nearest map planar points, both by PCA of the neighbours.
#pragma once

#include <optional>
#include <span>

#include <Eigen/Core>

namespace armap::registration {

struct Line {
  Eigen::Vector3d point;      // centroid of the neighbours
  Eigen::Vector3d direction;  // unit
};

struct Plane {
  Eigen::Vector3d point;   // centroid of the neighbours
  Eigen::Vector3d normal;  // unit; sign arbitrary (residuals are signed against it)
};

// Accepts the neighbours as a line when the largest covariance eigenvalue exceeds min_eigen_ratio times
// the middle one (LOAM uses 3). Needs at least 2 finite points.
std::optional<Line> fit_line(std::span<const Eigen::Vector3f> points, double min_eigen_ratio);

// Accepts the neighbours as a plane when every one lies within max_distance_m of the PCA plane and the
// points are not collinear (middle eigenvalue above 1e-6 m^2, i.e. a spread of ~1 mm). Needs >= 3 points.
std::optional<Plane> fit_plane(std::span<const Eigen::Vector3f> points, double max_distance_m);

}  // namespace armap::registration
