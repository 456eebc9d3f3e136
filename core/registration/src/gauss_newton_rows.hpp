// What the scan registration and the mount registration share: the residual rows of a
// correspondence, their normal equations, and when to search for correspondences again
// (README: "Solver", "When to search"). Internal to armap_registration.
#pragma once

#include <array>
#include <cstddef>

#include <Eigen/Core>

#include "armap/registration/degeneracy.hpp"
#include "armap/registration/feature_matcher.hpp"
#include "armap/registration/scan_to_map.hpp"

namespace armap::registration::detail {

// Sums of w J^T J and w J^T r over residual rows, for the perturbation (dtheta, dt).
struct NormalEquations {
  Matrix6d H = Matrix6d::Zero();
  Vector6d g = Vector6d::Zero();
  double weight_sum = 0.0;

  // One scalar row r = axis . (p - c), J = [(a x axis)^T, axis^T]: `a` is the point's offset from
  // the perturbation's rotation centre and `axis` the residual axis, both in the perturbation's frame.
  void add_row(const Eigen::Vector3d& a, const Eigen::Vector3d& axis, double r, double w) {
    Vector6d J;
    J.head<3>() = a.cross(axis);
    J.tail<3>() = axis;
    H.noalias() += (w * J) * J.transpose();
    g.noalias() += (w * r) * J;
  }
};

// The residual rows of `target` for a feature at offset d = p - target.point: r[k] = axes[k] . d
// (one row for a plane, two for a line). Returns the squared distance, sum of r[k]^2.
inline double residual_rows(const Correspondence& target, const Eigen::Vector3d& d, std::array<double, 2>& r) {
  r = {0.0, 0.0};
  double dist_sq = 0.0;
  for (int k = 0; k < target.axis_count; ++k) {
    r[static_cast<std::size_t>(k)] = target.axes[static_cast<std::size_t>(k)].dot(d);
    dist_sq += r[static_cast<std::size_t>(k)] * r[static_cast<std::size_t>(k)];
  }
  return dist_sq;
}

// Correspondences are searched again once the features may have moved search_displacement_m since
// the last search (bound: |dt| + |dtheta| x the farthest matched range, summed over steps), and at
// convergence if they moved more than that since, so a solution is always confirmed by matches
// found near it.
class SearchSchedule {
 public:
  enum class Next { kStep, kSearch, kConverged };

  explicit SearchSchedule(const RegistrationParams& params) : params_(params) {}
  void searched() { moved_m_ = 0.0; }
  Next after_step(const Eigen::Vector3d& dtheta, const Eigen::Vector3d& dt, double max_range_m) {
    moved_m_ += dt.norm() + dtheta.norm() * max_range_m;
    if (dtheta.norm() < params_.converged_rotation_rad && dt.norm() < params_.converged_translation_m) {
      return moved_m_ <= params_.search_displacement_m ? Next::kConverged : Next::kSearch;
    }
    return moved_m_ > params_.search_displacement_m ? Next::kSearch : Next::kStep;
  }

 private:
  const RegistrationParams& params_;
  double moved_m_ = 0.0;
};

}  // namespace armap::registration::detail
