// The pose-graph edges of the global optimisation (paper eq. 5): odometry edges between consecutive
// submaps and loop edges from the loop verification, each a measured relative pose with its
// information matrix.
//
// Order of every 6-vector and 6x6 matrix here (the same as core/gicp's): xi = (omega_xyz, v_xyz),
// the error of an estimate T against the measurement M is T = M * (so3_exp(omega), v): a rotation
// and a translation in the newer submap's axes (right perturbation). A GICP result's information
// between the two submaps is in this order already.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "armap/submap/submap.hpp"
#include "armap/types/pose.hpp"

namespace armap::global_opt {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

// A verified loop: T_older_newer maps the newer submap's points into the older one's frame.
struct LoopEdge {
  std::size_t older = 0, newer = 0;  // Submap::index
  Pose3d T_older_newer;
  Matrix6d information = Matrix6d::Identity();  // symmetric positive definite, order above
};

// An odometry edge between consecutive submaps (from = to - 1 in walk order).
struct OdometryEdge {
  std::size_t from = 0, to = 0;
  Pose3d T_from_to;
  Matrix6d information = Matrix6d::Identity();
};

// How much the odometry's relative pose between two submaps is trusted: a standard deviation that
// grows with the distance walked between them, with a floor. The odometry drifts 0.27-0.33 % per
// 10 m on the simulated walks (docs/odometry.md) and ~0.05 deg per 10 m in heading; the defaults
// are a few times looser, because the drift is not white and a loop must be able to bend it.
struct OdometryEdgeParams {
  double translation_sigma_per_m = 0.01;    // 1 cm per m walked
  double translation_sigma_min_m = 0.005;
  double rotation_sigma_per_m_rad = 0.001;  // 0.057 deg per m walked
  double rotation_sigma_min_rad = 0.0005;
};

// One edge per consecutive pair, T_from_to from the odometry's T_map_submap, information
// diag(1/sigma^2) from OdometryEdgeParams with the path walked between the two middle sweeps.
// std::invalid_argument for non-positive or non-finite parameters, non-finite poses, or submaps
// whose index is not their position.
std::vector<OdometryEdge> odometry_edges(std::span<const submap::Submap> submaps, const OdometryEdgeParams& params = {});

}  // namespace armap::global_opt
