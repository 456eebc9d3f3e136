// Global optimisation of the submaps' poses (paper IV-C, eq. 5-7) and of the tilted lidar's mount,
// in Ceres:
//
//   E = w1 * E_pose + E_loop
//   E_pose: SE(3) residuals of the odometry edges and the loop edges (robust loss on the loops)
//   E_loop: point-to-plane residuals of submap pairs (every loop pair and every consecutive pair):
//           each source point against the plane of its 5 nearest neighbours in the target under the
//           current estimate, plane rejected when one of the 5 is more than 0.1 m off it (robust loss)
//
// The first submap is held fixed. The pose graph alone is solved first; then the point-to-plane
// pairs are associated under the current estimate and solved, `outer_iterations` times.
//
// Mount (estimate_mount): one parameter block for the whole walk, delta = (rotation, translation)
// of the tilted lidar about its own origin and in its own axes:
//   T_base_lidar' = T_base_lidar * delta,   i.e. p_base' = T_corr * p_base with
//   T_corr = T_base_lidar * delta * T_base_lidar^-1 (base frame, the odometry's `correction`),
// applied to each of that lidar's points in the frame of the sweep it was seen from
// (Submap::point_scan). Its points are then matched only against planes of the reference lidar's
// points, inside each submap and across the pairs, which is what makes the mount observable;
// the reference lidar's own mount (and the IMU's) is the frame everything is expressed in.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "armap/global_opt/edges.hpp"
#include "armap/submap/submap.hpp"
#include "armap/types/pose.hpp"

namespace armap::global_opt {

struct PlaneTermParams {
  int neighbours = 5;                  // the paper's
  double max_plane_offset_m = 0.1;     // the paper's: a neighbour farther off rejects the plane
  double max_neighbour_distance_m = 0.3;  // k-NN search radius (3 voxels of 0.1 m)
  // The source point itself must be this close to the plane: where two surfaces meet, the 5
  // neighbours of a point on one of them can pass the plane test with a plane between the two,
  // 10-20 cm from the point, and such pairs pull the submaps askew (README: "Plane terms").
  double max_point_distance_m = 0.1;
  std::size_t max_points_per_pair = 500;    // source points per pair, evenly strided (README: "Plane terms")
  std::size_t max_points_per_submap = 500;  // tilted-lidar points per submap for the mount's own terms
  double sigma_m = 0.01;               // a point-to-plane residual's scale: residual / sigma enters E_loop
  // Cauchy at this distance: a point that far off a plane weighs half; the pose graph leaves the
  // submaps a few cm apart, so a scale of sigma_m would ignore most of a pair before its first step.
  double robust_scale_m = 0.05;
  // Point-to-plane terms between consecutive submaps too (the paper's), or between loop pairs only.
  bool consecutive_pairs = true;
};

struct MountParams {
  std::uint8_t lidar_id = 1;            // the lidar whose mount is estimated (tilted)
  std::uint8_t reference_lidar_id = 0;  // the lidar it is measured against (horizontal)
  Pose3d T_base_lidar;                  // the mount the odometry used for lidar_id's points in base
};

struct GlobalOptParams {
  double pose_weight = 1.0;   // w1 of eq. 7
  double loop_robust_scale = 3.0;  // Huber on the whitened loop residual (units of sigma)
  bool point_to_plane = true;      // false: the pose graph alone
  int outer_iterations = 3;        // associate + solve rounds (README: "Outer iterations")
  int max_solver_iterations = 15;  // Levenberg-Marquardt iterations per solve
  PlaneTermParams planes;
  bool estimate_mount = false;     // needs point_to_plane
  MountParams mount;
};

struct MountEstimate {
  Pose3d delta;         // in the lidar's frame (see above)
  Pose3d T_base_lidar;  // corrected: mount.T_base_lidar * delta
  Pose3d correction;    // base frame: T_base_lidar = correction * mount.T_base_lidar
  // Of delta, in the order (rotation xyz [rad], translation xyz [m]), lidar axes: Ceres' covariance
  // of the last solve scaled by the a-posteriori variance factor 2 * cost / (residuals - parameters),
  // since sigma_m is a guess, not a measured noise.
  Matrix6d covariance = Matrix6d::Zero();
  Vector6d sigma = Vector6d::Zero();  // sqrt of the diagonal
  bool covariance_ok = false;         // false: Ceres found the problem rank deficient
  std::size_t terms = 0;              // point-to-plane residuals of the lidar's points in the last solve
};

struct SolveStats {
  std::size_t plane_terms = 0;     // point-to-plane residuals (0 for the pose graph)
  std::size_t pairs = 0;           // submap pairs that gave at least one
  double initial_cost = 0, final_cost = 0;
  int solver_iterations = 0;
  double associate_s = 0, solve_s = 0;
};

struct GlobalOptResult {
  std::vector<Pose3d> T_map_submap;  // optimised, one per submap
  std::optional<MountEstimate> mount;
  SolveStats pose_graph;
  std::vector<SolveStats> outer;  // one per outer iteration
  double covariance_s = 0;
};

// std::invalid_argument for: no submaps, a submap whose index is not its position or with a
// non-finite pose, an edge to a submap that does not exist or from a submap to itself, a non-finite
// edge pose or information, an information that is not symmetric positive definite, parameters out
// of range (weights and scales > 0, outer_iterations >= 1, neighbours in [3, 64]), estimate_mount
// without point_to_plane or with a non-finite mount. Deterministic (single-threaded Ceres).
GlobalOptResult optimise(std::span<const submap::Submap> submaps, std::span<const OdometryEdge> odometry,
                         std::span<const LoopEdge> loops, const GlobalOptParams& params = {});

// Every sweep's pose after the optimisation: T_map_submap[i] * T_submap_scan, in walk order, with
// the sweep's number (Submap::scans) and stamp. std::invalid_argument when the sizes differ.
struct ScanPose {
  std::size_t scan = 0;
  TstUs stamp_tst_us = 0;
  Pose3d T_map_base;
};
std::vector<ScanPose> scan_poses(std::span<const submap::Submap> submaps, std::span<const Pose3d> T_map_submap);

// The same with the correction blended between neighbouring submaps instead of a step at each
// submap's border: a sweep between the middle sweeps of submaps i and i+1 (by stamp) gets
// C = interpolate(C_i, C_i+1, s) * T_map_base_odometry with C_k = T_map_submap[k] * odometry's
// T_map_submap_k^-1; before the first and after the last middle sweep, that submap's C.
std::vector<ScanPose> scan_poses_blended(std::span<const submap::Submap> submaps, std::span<const Pose3d> T_map_submap);

}  // namespace armap::global_opt
