#include "armap/global_opt/plane_fit.hpp"

#include <cmath>

#include <Eigen/Eigenvalues>

namespace armap::global_opt {

std::optional<Plane> fit_plane(std::span<const Eigen::Vector3f> points, double max_offset_m) {
  if (points.size() < 3) return std::nullopt;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3f& p : points) c += p.cast<double>();
  c /= static_cast<double>(points.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3f& p : points) {
    const Eigen::Vector3d d = p.cast<double>() - c;
    scatter += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  if (eig.info() != Eigen::Success) return std::nullopt;
  // Points on a line (or one spot) have no plane: the middle eigenvalue vanishes as well.
  const double spread = eig.eigenvalues()(2);
  if (!(spread > 0) || eig.eigenvalues()(1) < 1e-6 * spread) return std::nullopt;
  Plane plane{eig.eigenvectors().col(0).normalized(), c};
  for (const Eigen::Vector3f& p : points) {
    if (std::abs(plane.distance(p.cast<double>())) > max_offset_m) return std::nullopt;
  }
  return plane;
}

}  // namespace armap::global_opt
