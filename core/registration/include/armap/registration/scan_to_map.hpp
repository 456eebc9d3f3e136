// Scan-to-map registration of LOAM (paper IV-B; Zhang & Singh 2014 sec. VI): each edge feature is
// matched to the line through its nearest map edges, each planar feature to the plane through its
// nearest map planar points; Gauss-Newton with IRLS robust weights on SE(3), with solution remapping
// in degenerate directions (degeneracy.hpp).
//
// Perturbation (the order of every 6-vector and 6x6 matrix here): xi = (dtheta_xyz, dt_xyz),
//   R <- so3_exp(dtheta) * R,   t <- t + dt,
// i.e. a rotation about the base origin expressed in map axes, then a translation in the map frame.
// Translation eigen-directions are therefore map directions (a corridor's axis shows up as itself).
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

#include "armap/core/pose.hpp"
#include "armap/registration/degeneracy.hpp"
#include "armap/registration/feature_map.hpp"
#include "armap/registration/local_geometry.hpp"
#include "armap/registration/robust_kernel.hpp"

namespace armap::registration {

struct RegistrationParams {
  int max_iterations = 10;            // Gauss-Newton steps, searches included
  int neighbours = 5;                 // LOAM's k
  float max_correspondence_m = 1.0f;  // every neighbour must lie within this of the transformed feature
  // Cauchy at 5 cm, measured against Huber and 2-20 cm (README): Cauchy has a third of Huber's rotation
  // error with 30 % outliers; 5 cm leaves 1-2 cm sensor noise almost unweighted (w >= 0.86) while a corner
  // mismatch 5 cm off gets half weight. 2 cm is slightly more accurate but needs up to 15 iterations.
  RobustKernel kernel = RobustKernel::kCauchy;
  double robust_scale_m = 0.05;
  double converged_rotation_rad = 1e-5, converged_translation_m = 1e-4;
  // Threshold on the eigenvalues of the normalised normal matrix (degeneracy.hpp). Measured in the
  // README: a bare corridor's axis sits at 0.0015, one end wall 20 m away lifts it to 0.009, the
  // weakest direction of a room is 0.17. Below 0.005, fewer than 1 match in 200 constrain it.
  double degeneracy_eigenvalue = 0.005;
  // L of the normalisation: a rotation is compared with the translation it causes at this range. 1 m,
  // not the scan's mean range: a corridor's roll moves points by their distance from the axis (~1 m),
  // and normalising by a 15 m mean range would flag that well-measured rotation as degenerate.
  double degeneracy_lever_arm_m = 1.0;
  double line_eigen_ratio = 3.0;       // LOAM: largest neighbour eigenvalue > 3x the middle one
  double plane_max_distance_m = 0.05;  // every neighbour within this of the fitted plane
  // Correspondences are searched again once the features may have moved this far since the last
  // search (|dt| + |dtheta| * farthest matched range, summed over steps), and at convergence if they
  // moved farther than this since. Half the planar map spacing: a feature's 5 nearest map points then
  // stay mostly the same points on the same plane, and the Gauss-Newton steps in between only
  // re-linearise, at a tenth of a search's cost. Measured in the README: 2 searches instead of 3 (5 cm)
  // or 10 (every step) against a noisy map, same error. 0: search at every step.
  double search_displacement_m = 0.1;
  // Fewer matches than this and the solution is noise-driven: not converged, pose left at the prior.
  int min_matches = 20;
  // A match whose residual is below this many robust scales counts as an inlier in the statistics.
  double inlier_scales = 3.0;
};

struct RegistrationResult {
  Pose3d T_map_base;                // refined (the initial pose when nothing could be matched)
  int iterations = 0;               // Gauss-Newton steps
  int correspondence_searches = 0;  // k-NN + line / plane fitting passes (the expensive part)
  bool converged = false;           // the last step was below both convergence thresholds
  // Statistics of the last linearisation (at the pose before the final step, which is below the
  // convergence thresholds when converged), so no extra correspondence pass is paid for them.
  int edge_matches = 0, planar_matches = 0;  // accepted correspondences (line / plane fit passed)
  double edge_rms_m = 0, planar_rms_m = 0;   // RMS residual of the inlier matches
  double inlier_fraction = 0;                // inlier matches / finite input features
  Eigen::Matrix<double, 6, 1> eigenvalues = Eigen::Matrix<double, 6, 1>::Zero();       // normalised, ascending
  Eigen::Matrix<double, 6, 6> eigenvectors = Eigen::Matrix<double, 6, 6>::Identity();  // scaled coordinates
  bool degenerate = false;
  int degenerate_directions = 0;
  // J^T W J (rotation xyz rad, translation xyz m; see the perturbation above) for unit residual variance;
  // divide by sigma^2 of the residuals for an information matrix of the pose.
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();
};

class ScanToMapRegistration {
 public:
  explicit ScanToMapRegistration(const RegistrationParams& params = {});

  // edges_base / planars_base: features in the base frame (non-finite points are ignored).
  // Throws std::invalid_argument if the initial pose is not finite.
  RegistrationResult align(const FeatureMap& map, std::span<const Eigen::Vector3f> edges_base,
                           std::span<const Eigen::Vector3f> planars_base, const Pose3d& initial_T_map_base);

  const RegistrationParams& params() const { return params_; }

 private:
  struct EdgeMatch {
    int index;
    Eigen::Vector3d point;   // on the line
    Eigen::Vector3d u1, u2;  // orthonormal, perpendicular to the line: the two residual rows
  };
  struct PlaneMatch {
    int index;
    Eigen::Vector3d point;
    Eigen::Vector3d normal;
  };
  void find_edges(const FeatureMap& map, std::span<const Eigen::Vector3f> edges, const Pose3d& pose);
  void find_planes(const FeatureMap& map, std::span<const Eigen::Vector3f> planars, const Pose3d& pose);

  RegistrationParams params_;
  std::vector<Eigen::Vector3f> neighbours_;
  std::vector<EdgeMatch> edge_matches_;
  std::vector<PlaneMatch> plane_matches_;
  double max_range_m_ = 0.0;  // farthest matched feature from the base origin, last search
};

}  // namespace armap::registration
