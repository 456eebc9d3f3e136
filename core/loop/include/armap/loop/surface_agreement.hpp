// How well two registered submaps' surfaces coincide, measured across the surfaces rather than to
// the nearest voxel centre: GICP's inlier RMSE is the distance to the nearest 0.1 m voxel mean,
// which the voxel spacing dominates (5.8-9 cm for right and wrong loops alike in the office bundle,
// README "Signals"), while the point-to-plane distance of a right loop is the voxel means' noise.
// And the overlap of the vertical surfaces only: floor and ceiling are everywhere, so a wrong place
// shares them as well as the right one (GICP's inlier ratio of a wrong office pair was 0.5-0.7);
// walls, doors and furniture say where in the plan a place is.
#pragma once

#include "armap/gicp/prepared_cloud.hpp"
#include "armap/types/pose.hpp"

namespace armap::loop {

struct SurfaceAgreementParams {
  double max_distance_m = 0.2;       // a point's nearest point on the other cloud at most this far
  double normal_agreement_deg = 30;  // and their normals within this angle: the same surface
  double plane_inlier_m = 0.05;      // a wall inlier: point-to-plane distance at most this
  double wall_max_normal_z = 0.5;    // |n_z| below this (in the submap's frame, z up): a vertical surface
};

struct SurfaceAgreement {
  int matched = 0;            // newer points with an agreeing older point within max_distance_m
  double plane_rmse_m = 0;    // RMS point-to-plane distance (older's normal) of those
  // Share of each cloud's vertical-surface points that lie on the other's (within plane_inlier_m,
  // normals agreeing), with the counts.
  int wall_points_newer = 0, wall_inliers_newer = 0;
  int wall_points_older = 0, wall_inliers_older = 0;
  double wall_overlap_newer = 0, wall_overlap_older = 0;
  double wall_overlap() const { return wall_overlap_newer < wall_overlap_older ? wall_overlap_newer : wall_overlap_older; }
};

// std::invalid_argument for non-positive or non-finite sizes or an angle outside (0, 90].
void validate(const SurfaceAgreementParams& params);

// At T_older_newer (newer's points into older's frame). Deterministic; two nearest-point passes.
SurfaceAgreement surface_agreement(const gicp::PreparedCloud& older, const gicp::PreparedCloud& newer,
                                   const Pose3d& T_older_newer, const SurfaceAgreementParams& params = {});

// The newer points facing `direction_older` (|n . u| >= cos 60 deg, normals in older's axes at
// T_older_newer) that lie on an agreeing older surface within plane_inlier_m: the surfaces that
// notice a move along u. Sliding along a wall keeps the wall's own points on it, so a count over all
// points barely changes for a pose 1.5 m along a corridor-like room; a count over the faces across
// the move does (README "Ambiguity").
int facing_inliers(const gicp::PreparedCloud& older, const gicp::PreparedCloud& newer, const Pose3d& T_older_newer,
                   const Eigen::Vector3d& direction_older, const SurfaceAgreementParams& params = {});

}  // namespace armap::loop
