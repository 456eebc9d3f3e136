// Registers a loop candidate (GICP from the candidate's initial pose, older submap the target) and
// decides whether it is a loop, from several signals, each for its own reason (README "Verdict"):
//   1. the registration converged;
//   2. overlap: enough of the newer submap lies on the older one's surfaces and the other way round
//      (a far pass down a corridor shares only part of the view: 0.15-0.56 in the GICP bench);
//   2b. wall overlap: the same for the vertical surfaces alone, which say where in the plan a place
//      is (floor and ceiling are everywhere; surface_agreement.hpp);
//   3. inlier RMSE, across the surfaces: the shared surfaces coincide (a pose a few cm off leaves a
//      few cm);
//   4. the information's weakest eigenvalue per correspondence: a corridor slides along its axis;
//   5. consistency with the odometry: the correction the loop implies is within the drift the
//      odometry can have gathered over the path between the two submaps (drift_model.hpp);
//   6. ambiguity: no clearly different pose fits about as well (ambiguity.hpp).
// The first failing check is the verdict; later checks are not run once one fails (the ambiguity
// restarts cost ~6 registrations). Consistency between accepted loops is pairwise_consistency.hpp.
// The paper's test (fitness < 0.1 m^2 at 0.5 m) is recorded as a signal only: it passes poses
// 0.5 m / 5 deg off.
#pragma once

#include <optional>
#include <string_view>

#include "armap/gicp/gicp.hpp"
#include "armap/loop/ambiguity.hpp"
#include "armap/loop/candidate.hpp"
#include "armap/loop/drift_model.hpp"
#include "armap/loop/surface_agreement.hpp"

namespace armap::loop {

enum class Verdict {
  kAccepted,
  kRegistrationFailed,     // GICP did not converge (or had too few points / correspondences)
  kLowOverlap,             // inlier_ratio or target_overlap below the minimum
  kLowWallOverlap,         // the vertical surfaces' overlap (either way) below the minimum
  kHighRmse,               // point-to-plane RMSE of the matched points above the maximum
  kWeakConstraint,         // min eigenvalue per correspondence below the minimum
  kOdometryInconsistent,   // the implied correction exceeds the odometry's drift bound
  kAmbiguous,              // another pose fits about as well
  kPairwiseInconsistent,   // outside the largest mutually consistent set of loops (pairwise_consistency.hpp)
};
// "accepted", "registration_failed", "low_overlap", "low_wall_overlap", "high_rmse", "weak_constraint",
// "odometry_inconsistent", "ambiguous", "pairwise_inconsistent".
std::string_view verdict_name(Verdict v);
std::optional<Verdict> verdict_from_name(std::string_view name);

struct VerifierParams {
  gicp::GicpParams gicp;                        // the registration (core/gicp defaults)
  double min_inlier_ratio = 0.5;                // newer's voxels within 0.2 m of older's surfaces
  double min_target_overlap = 0.5;              // older's voxels within 0.2 m of newer's
  double min_wall_overlap = 0.5;                // vertical-surface points on the other's, both ways
  double max_plane_rmse_m = 0.05;               // RMS point-to-plane distance of the matched points
  SurfaceAgreementParams surface;
  double min_eigenvalue_per_correspondence = 4;  // a corridor's axis reads ~0.5, a room's weakest 20-40
  bool check_odometry = true;                   // off: geometry and other loops only (the bench's long-walk case)
  DriftModel drift;
  AmbiguityParams ambiguity;
  // Pose-graph information = information_scale * GICP's J^T W J (README "Information"): GICP's
  // matrix counts every voxel as an independent measurement and is 20-470x too confident at 0.2 m
  // voxels. 0.002: just below the smallest scale measured on the simulated walks (0.0021-0.050,
  // scale = 5.35 / median of e^T H e of right loops against the truth; chi-square(6) median 5.35).
  double information_scale = 0.002;
  double paper_fitness_m2 = 0.1;                // the paper's threshold, for the recorded signal only
};

struct LoopSignals {
  gicp::GicpStatus status = gicp::GicpStatus::kTooFewPoints;
  int iterations = 0;
  int source_points = 0, target_points = 0, correspondences = 0, inliers = 0;
  double inlier_ratio = 0, target_overlap = 0, inlier_rmse_m = 0;
  double fitness_sum_m2 = 0, fitness_mean_m2 = 0;
  bool paper_test_passes = false;               // fitness_mean_m2 < paper_fitness_m2
  double min_eigenvalue = 0, min_eigenvalue_per_correspondence = 0;
  PoseDifference initial_to_registered;         // how far GICP moved from the initial pose
  PoseDifference odometry_correction;           // registered against the odometry's relative pose
  DriftBound odometry_bound;                    // allowed after the path between the two
  SurfaceAgreement surface;                     // at the registered pose
  AmbiguityResult ambiguity;
};

struct LoopResult {
  LoopCandidate candidate;
  Pose3d T_older_newer;                  // registered (the initial pose when no step was taken)
  LoopSignals signals;
  Verdict verdict = Verdict::kRegistrationFailed;
  // For a pose graph, accepted loops only (zero otherwise): the relative pose's information in the
  // right perturbation T_older_newer * (so3_exp(w), v), order (w_xyz [rad], v_xyz [m]), newer's
  // axes (gicp.hpp), scaled by information_scale.
  gicp::Matrix6d information = gicp::Matrix6d::Zero();
  bool accepted() const { return verdict == Verdict::kAccepted; }
};

class LoopVerifier {
 public:
  // std::invalid_argument for a parameter out of range (GICP's own checks included).
  explicit LoopVerifier(const VerifierParams& params = {});

  // older: the candidate's older submap prepared for GICP (the target), newer: its newer one.
  LoopResult verify(const gicp::PreparedCloud& older, const gicp::PreparedCloud& newer, const LoopCandidate& candidate);

  const VerifierParams& params() const { return params_; }

 private:
  VerifierParams params_;
  gicp::Gicp gicp_;
};

}  // namespace armap::loop
