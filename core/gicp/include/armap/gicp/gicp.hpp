// Generalized-ICP (Segal, Haehnel & Thrun, RSS 2009) between two prepared clouds: each source point
// is matched to its nearest target point, and the pose minimises the sum of squared Mahalanobis
// distances d^T (C_t + R C_s R^T)^-1 d, d = T s - p, with the plane-regularised covariances of
// covariance.hpp. Levenberg-Marquardt on SO(3) x R^3, one correspondence search per step.
//
// Perturbation (the order of every 6-vector and 6x6 matrix here): xi = (omega_xyz, v_xyz),
//   R <- R * so3_exp(omega),   t <- t + R * v,
// i.e. T_target_source <- T_target_source * (so3_exp(omega), v): a rotation about the source
// origin and a translation, both in source axes (GTSAM's and Sophus' right perturbation, first order).
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "armap/gicp/prepared_cloud.hpp"
#include "armap/registration/robust_kernel.hpp"
#include "armap/types/pose.hpp"

namespace armap::gicp {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

struct GicpParams {
  double max_correspondence_distance_m = 1.0;  // no correspondence beyond (README: "Parameters")
  int max_iterations = 30;                     // Levenberg-Marquardt steps (one search each), in [1, 1000]
  // Converged when an accepted step is below both (README: "Convergence").
  double converged_rotation_rad = 1e-4, converged_translation_m = 1e-4;
  // IRLS on r = sqrt((eps_s + eps_t) d^T M d), which is the point-to-plane distance [m] when the
  // two normals agree. Empty: plain least squares (README: "Robust kernel").
  std::optional<registration::RobustKernel> kernel = registration::RobustKernel::kCauchy;
  double robust_scale_m = 0.05;
  // The first step's scale is max_correspondence_distance_m, each next one this much smaller, down
  // to robust_scale_m (README: "Robust kernel"); 0: robust_scale_m from the start. In [0, 1).
  double robust_scale_anneal = 0.1;
  // While the scale anneals, every coarse_stride-th source point only (README: "Solver"); 1: all.
  // In [1, 64].
  int coarse_stride = 4;
  int min_correspondences = 20;          // fewer: no step, not converged; in [6, 2^31)
  double inlier_distance_m = 0.2;        // inlier_ratio and target_overlap count points this close
  double fitness_distance_m = 0.5;       // the paper's fitness counts correspondences this close
  double lm_initial_lambda = 1e-4;       // damping, relative to diag(H)
  int lm_max_tries = 8;                  // damped solves per step before giving up on descent
};

enum class GicpStatus {
  kConverged,              // a step was below both thresholds: the pose is where the last search was
  kMaxIterations,          // max_iterations searches without converging
  kNoDescent,              // no damped step lowered the cost (lm_max_tries refusals): stopped there
  kTooFewPoints,           // a cloud has fewer than min_correspondences points: no step taken
  kTooFewCorrespondences,  // a search found fewer than min_correspondences: stopped there
  kEvaluated,              // Gicp::evaluate: the signals of a given pose, no optimisation
};

// Every figure below the pose is evaluated at T_target_source itself, by a search there after the
// last step: exactly the signals of the pose returned (README: "Result").
struct GicpResult {
  Pose3d T_target_source;  // the initial pose when no step was taken
  GicpStatus status = GicpStatus::kTooFewPoints;
  bool converged = false;  // status == kConverged
  int iterations = 0;      // Levenberg-Marquardt steps, one nearest-point search each (the final one not counted)
  int source_points = 0, target_points = 0;
  int correspondences = 0;  // source points whose nearest target point is within max_correspondence_distance_m
  int inliers = 0;          // ... within inlier_distance_m
  double inlier_ratio = 0.0;    // inliers / source_points
  double inlier_rmse_m = 0.0;   // RMS nearest-point distance of the inliers
  double target_overlap = 0.0;  // share of target points with a source point within inlier_distance_m
  int fitness_count = 0;        // source points whose nearest target point is within fitness_distance_m
  double fitness_sum_m2 = 0.0;  // sum of their squared distances (the paper's fitness, IV-C)
  double fitness_mean_m2 = 0.0; // their mean (PCL getFitnessScore(fitness_distance_m^2))
  double cost = 0.0;            // sum over correspondences of (robust) d^T M d
  // J^T W J of the correspondences at the result, W = w_i M_i (w_i: robust weight, 1 without
  // kernel), in the perturbation above: rotation xyz [rad], translation xyz [m], source axes.
  // Units: covariances are in m^2 with eigenvalues (eps, 1, 1), so a plane's normal direction
  // weighs 1 / (eps_s + eps_t) per correspondence.
  Matrix6d information = Matrix6d::Zero();
  Vector6d information_eigenvalues = Vector6d::Zero();  // ascending
  double min_eigenvalue = 0.0;                          // information_eigenvalues(0)
};

class Gicp {
 public:
  // Throws std::invalid_argument unless every parameter is in its range.
  explicit Gicp(const GicpParams& params = {});

  // Registers source onto target from initial_T_target_source (std::invalid_argument if not
  // finite). The clouds are not modified and may be reused for any number of pairs.
  GicpResult align(const PreparedCloud& target, const PreparedCloud& source, const Pose3d& initial_T_target_source);

  // The signals of T_target_source as given (status kEvaluated, iterations 0): what a verification
  // reads for a pose found elsewhere (the odometry's, another loop's).
  GicpResult evaluate(const PreparedCloud& target, const PreparedCloud& source, const Pose3d& T_target_source);

  const GicpParams& params() const { return params_; }

 private:
  struct Normal;
  enum class Step { kMoved, kConverged, kNoDescent };
  enum class Pass { kStep, kTest, kResult };
  void optimise(const PreparedCloud& target, const PreparedCloud& source, GicpResult& r);
  Step step(const PreparedCloud& target, const PreparedCloud& source, const Normal& n, Pose3d& T, double& lambda);
  // Fewer points than this in the coarse steps' subset: no coarse steps.
  static constexpr std::size_t kMinCoarsePoints = 1000;
  void search(const PreparedCloud& target, const PreparedCloud& source, const Pose3d& T, float max_distance_m,
              std::size_t stride);
  Normal linearise(const PreparedCloud& target, const PreparedCloud& source, const Pose3d& T,
                   const Eigen::Matrix3d& R_covariance, Pass pass);
  double weight(double d2, const PreparedCloud& source, const PreparedCloud& target) const;
  double cost_of(double d2, const PreparedCloud& source, const PreparedCloud& target) const;
  // searched: the last search was at r.T_target_source, out to max_correspondence_distance_m.
  void fill_signals(const PreparedCloud& target, const PreparedCloud& source, GicpResult& r, bool searched);

  GicpParams params_;
  double scale_m_;  // the kernel's scale at this step
  std::vector<std::int32_t> match_;   // per source point: nearest target point, -1 none
  std::vector<float> distance_sq_;    // and its squared distance
  std::vector<float> weight_;         // and its robust weight at the last linearisation
};

}  // namespace armap::gicp
