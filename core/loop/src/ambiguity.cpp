#include "armap/loop/ambiguity.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <Eigen/Eigenvalues>

#include "armap/loop/drift_model.hpp"

namespace armap::loop {

void validate(const AmbiguityParams& p) {
  for (const double v : {p.shift_m, p.yaw_rad, p.distinct_translation_m, p.distinct_rotation_rad})
    if (!std::isfinite(v) || v <= 0) throw std::invalid_argument("ambiguity: sizes must be finite and > 0");
  if (!(p.min_inlier_share > 0 && p.min_inlier_share <= 1))
    throw std::invalid_argument("ambiguity: min_inlier_share must be in (0, 1]");
  if (p.max_iterations < 1) throw std::invalid_argument("ambiguity: max_iterations must be >= 1");
}

Eigen::Matrix3d weak_translation_directions(const gicp::Matrix6d& information) {
  const Eigen::Matrix3d Hrr = information.topLeftCorner<3, 3>();
  const Eigen::Matrix3d Hrt = information.topRightCorner<3, 3>();
  const Eigen::Matrix3d Htt = information.bottomRightCorner<3, 3>();
  // Rotation free: what the clouds say about translation alone. A rank-deficient rotation block
  // (no data) leaves the plain translation block.
  Eigen::Matrix3d marginal = Htt;
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(Hrr);
  if (ldlt.info() == Eigen::Success && ldlt.isPositive() && Hrr.diagonal().minCoeff() > 0)
    marginal = Htt - Hrt.transpose() * ldlt.solve(Hrt);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(0.5 * (marginal + marginal.transpose()));
  return es.eigenvectors();  // ascending eigenvalues: column 0 is the weakest
}

AmbiguityResult test_ambiguity(const gicp::PreparedCloud& target, const gicp::PreparedCloud& source,
                               const gicp::GicpResult& registered, const SurfaceAgreement& agreement,
                               const gicp::GicpParams& gicp_params, const AmbiguityParams& params,
                               const SurfaceAgreementParams& surface, const std::optional<DriftBound>& odometry_bound) {
  validate(params);
  AmbiguityResult out;
  if (!params.enabled || agreement.wall_inliers_newer + agreement.wall_inliers_older <= 0) return out;
  out.tested = true;
  gicp::GicpParams restart = gicp_params;
  restart.max_iterations = params.max_iterations;
  gicp::Gicp gicp(restart);

  const Pose3d& T = registered.T_target_source;
  const Eigen::Matrix3d weak = weak_translation_directions(registered.information);
  const double shift = odometry_bound ? std::min(params.shift_m, odometry_bound->translation_m) : params.shift_m;
  const double yaw = odometry_bound ? std::min(params.yaw_rad, odometry_bound->rotation_rad) : params.yaw_rad;
  std::vector<Pose3d> starts;
  if (shift > params.distinct_translation_m)
    for (int k = 0; k < 2; ++k)
      for (const double sign : {1.0, -1.0})
        starts.push_back(T * Pose3d(Eigen::Quaterniond::Identity(), sign * shift * weak.col(k)));
  if (yaw > params.distinct_rotation_rad)
    for (const double sign : {1.0, -1.0})
      starts.push_back(T * Pose3d(so3_exp(Eigen::Vector3d(0, 0, sign * yaw)), Eigen::Vector3d::Zero()));

  for (const Pose3d& start : starts) {
    const gicp::GicpResult alt = gicp.align(target, source, start);
    ++out.starts;
    if (alt.status != gicp::GicpStatus::kConverged && alt.status != gicp::GicpStatus::kMaxIterations) continue;
    const PoseDifference d = pose_difference(T, alt.T_target_source);
    if (d.translation_m <= params.distinct_translation_m && d.rotation_rad <= params.distinct_rotation_rad) continue;
    if (odometry_bound && !within(d, *odometry_bound)) continue;  // the odometry check would refuse it
    ++out.distinct;
    // Compare the two poses on what notices the move between them: the faces across it for a
    // shift, the vertical surfaces for a turn on the spot.
    double share = 0;
    const Eigen::Vector3d move = alt.T_target_source.translation() - T.translation();
    if (d.translation_m > params.distinct_translation_m) {
      const int here = facing_inliers(target, source, T, move, surface);
      const int there = facing_inliers(target, source, alt.T_target_source, move, surface);
      share = here > 0 ? static_cast<double>(there) / static_cast<double>(here) : 1.0;
    } else {
      const SurfaceAgreement a = surface_agreement(target, source, alt.T_target_source, surface);
      share = static_cast<double>(a.wall_inliers_newer + a.wall_inliers_older) /
              static_cast<double>(agreement.wall_inliers_newer + agreement.wall_inliers_older);
    }
    if (share > out.best_alternative_inlier_share) {
      out.best_alternative_inlier_share = share;
      out.best_alternative_translation_m = d.translation_m;
      out.best_alternative_rotation_rad = d.rotation_rad;
    }
  }
  out.ambiguous = out.best_alternative_inlier_share >= params.min_inlier_share;
  return out;
}

}  // namespace armap::loop
