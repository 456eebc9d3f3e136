// Registration of one lidar's mounting against a map built by the others: the correction C of its
// T_base_lidar that makes its features, seen from many base poses, lie on the map's surfaces.
//
// Where the scan-to-map registration solves one pose for one sweep, this solves one mount for many
// sweeps whose base poses the other lidar already fixed: min over C of
//   sum_i sum_q rho(axis . (T_map_base_i * C * q - point)),
// Gauss-Newton with the same correspondences (feature_matcher.hpp), robust kernel and search
// schedule as scan_to_map.hpp. Walking gives the sweeps different viewpoints, so all six directions
// of C become observable without the rig standing still; a direction the sweeps do not constrain
// (a corridor walked straight: its axis) is held and reported.
//
// Perturbation: C <- (so3_exp(dtheta) * R_C, t_C + dt) in the base frame, rotation about the base
// origin; new T_base_lidar = C * T_base_lidar used for the features.
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

#include "armap/types/pose.hpp"
#include "armap/registration/degeneracy.hpp"
#include "armap/registration/feature_map.hpp"
#include "armap/registration/scan_to_map.hpp"

namespace armap::registration {

// One sweep of the lidar being calibrated: its features in base (through the mount in use) and the
// base pose at the sweep's stamp.
struct MountObservation {
  Pose3d T_map_base;
  std::vector<Eigen::Vector3f> edges_base, planars_base;
};

struct MountRegistrationResult {
  Pose3d correction;  // new T_base_lidar = correction * T_base_lidar
  bool converged = false;
  int iterations = 0;
  int matches = 0;
  double planar_rms_m = 0.0;  // inlier planar residual RMS at the solution
  Vector6d eigenvalues = Vector6d::Zero();  // of the normalised normal matrix (degeneracy.hpp)
  int degenerate_directions = 0;  // held at the initial correction (not observed)
};

// `initial`: the correction to start from (identity: the mount in use). params: the registration's
// matching, kernel, convergence and degeneracy settings; max_iterations overrides its cap.
MountRegistrationResult register_mount(const FeatureMap& map, std::span<const MountObservation> observations,
                                       const Pose3d& initial, const RegistrationParams& params, int max_iterations);

}  // namespace armap::registration
