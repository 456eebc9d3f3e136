// Scan-to-map registration of LOAM (paper IV-B; Zhang & Singh 2014 sec. VI): each feature is matched
// to the line or plane through its nearest map features (feature_matcher.hpp) and the pose is refined
// by Gauss-Newton with IRLS robust weights on SE(3). Without a motion prior, directions the scan does
// not constrain are held at the initial pose (solution remapping, degeneracy.hpp); with one, the scan
// and the prior are weighed against each other.
//
// Perturbation (the order of every 6-vector and 6x6 matrix here): xi = (dtheta_xyz, dt_xyz),
//   R <- so3_exp(dtheta) * R,   t <- t + dt,
// i.e. a rotation about the base origin expressed in map axes, then a translation in the map frame.
// Translation eigen-directions are therefore map directions (a corridor's axis shows up as itself).
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

#include "armap/types/range_runner.hpp"
#include "armap/types/feature_kind.hpp"
#include "armap/types/pose.hpp"
#include "armap/registration/degeneracy.hpp"
#include "armap/registration/feature_map.hpp"
#include "armap/registration/feature_matcher.hpp"
#include "armap/registration/robust_kernel.hpp"

namespace armap::registration {

struct RegistrationParams {
  MatchParams match;
  int max_iterations = 10;  // Gauss-Newton steps, searches included
  RobustKernel kernel = RobustKernel::kCauchy;
  double robust_scale_m = 0.05;  // README: "Robust kernel and scale"
  double converged_rotation_rad = 1e-5, converged_translation_m = 1e-4;
  double search_displacement_m = 0.1;  // search again once features may have moved this far (README)
  int min_matches = 20;                // fewer: noise-driven, pose left at the initial one
  double inlier_scales = 3.0;          // a residual below this many robust scales is an inlier
  // Residual sigma of one match: weighs the scan against a motion prior (README: "Scan and prior").
  double match_sigma_m = 0.025;
  // A direction with less than this share of the scan's information is degenerate (degeneracy.hpp,
  // README: "Degeneracy"); without a prior it is held at the initial pose.
  double degeneracy_eigenvalue = 0.005;
  double degeneracy_lever_arm_m = 1.0;  // rotations count as the displacement they cause here
};

// What the motion model predicts for the pose: its mean and information (inverse covariance) in the
// perturbation coordinates above.
struct PosePrior {
  Pose3d mean;
  Matrix6d information = Matrix6d::Zero();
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
  // Spectrum of the normalised normal matrix (degeneracy.hpp): ascending; eigenvectors as columns in
  // the scaled coordinates.
  Vector6d eigenvalues = Vector6d::Zero();
  Matrix6d eigenvectors = Matrix6d::Identity();
  // The scan's own marginal uncertainty (per match_sigma_m): the largest 1-sigma over translation
  // directions (m) and over rotation directions (rad), from the inverse of its information.
  double translation_sigma_m = 0, rotation_sigma_rad = 0;
  double translation_sigma_min_m = 0;  // the best-known translation direction's 1-sigma
  bool degenerate = false;
  int degenerate_directions = 0;  // below degeneracy_eigenvalue (held at the initial pose without prior)
  // J^T W J (rotation xyz rad, translation xyz m) for unit residual variance; divide by
  // match_sigma_m^2 for the scan's information matrix of the pose.
  Matrix6d information = Matrix6d::Zero();
};

class ScanToMapRegistration {
 public:
  explicit ScanToMapRegistration(const RegistrationParams& params = {});

  // edges_base / planars_base: features in the base frame (non-finite points are ignored).
  // Throws std::invalid_argument if the initial pose or the prior is not finite.
  RegistrationResult align(const FeatureMap& map, std::span<const Eigen::Vector3f> edges_base,
                           std::span<const Eigen::Vector3f> planars_base, const Pose3d& initial_T_map_base,
                           const PosePrior* prior = nullptr);

  const RegistrationParams& params() const { return params_; }

  // The correspondence search (the k-NN and the line / plane fits, ~40 % of the odometry's time)
  // in kSearchPieces pieces on the caller's threads; the matches are concatenated in the pieces'
  // order, so the result is the one-thread result bit for bit. Empty: one thread.
  void set_range_runner(RangeRunner run) { run_ = std::move(run); }
  static constexpr std::size_t kSearchPieces = 8;
  static constexpr std::size_t kMinFeaturesToSplit = 1024;  // fewer: not worth waking a thread

 private:
  struct Match {
    FeatureKind kind;
    int index;
    Correspondence target;
  };
  // One piece of a search: its own matcher (the matcher's neighbour buffers are its scratch).
  struct SearchPiece {
    FeatureMatcher matcher;
    std::vector<Match> matches;
    double max_range_m = 0.0;
  };
  void search(const FeatureMap& map, const PerFeatureKind<std::span<const Eigen::Vector3f>>& features,
              const Pose3d& pose);

  RegistrationParams params_;
  std::vector<SearchPiece> pieces_;
  RangeRunner run_;
  std::vector<Match> matches_;
  double max_range_m_ = 0.0;  // farthest matched feature from the base origin, last search
};

}  // namespace armap::registration
