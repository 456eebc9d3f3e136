#include "armap/registration/scan_to_map.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "gauss_newton_rows.hpp"

namespace armap::registration {
namespace {

struct ResidualStats {
  double sum_sq = 0.0;
  int inliers = 0;
  double rms() const { return inliers > 0 ? std::sqrt(sum_sq / inliers) : 0.0; }
};

void validate(const RegistrationParams& p) {
  if (p.max_iterations < 1 || p.max_iterations > 1000) throw std::invalid_argument("max_iterations in [1, 1000]");
  if (!(p.robust_scale_m > 0.0)) throw std::invalid_argument("robust_scale_m > 0");
  if (!(p.converged_rotation_rad >= 0.0) || !(p.converged_translation_m >= 0.0)) {
    throw std::invalid_argument("convergence thresholds >= 0");
  }
  if (!(p.degeneracy_eigenvalue >= 0.0)) throw std::invalid_argument("degeneracy_eigenvalue >= 0");
  if (!(p.degeneracy_lever_arm_m > 0.0)) throw std::invalid_argument("degeneracy_lever_arm_m > 0");
  if (!(p.match_sigma_m > 0.0)) throw std::invalid_argument("match_sigma_m > 0");
  if (!(p.search_displacement_m >= 0.0)) throw std::invalid_argument("search_displacement_m >= 0");
  if (p.min_matches < 6) throw std::invalid_argument("min_matches >= 6 (six degrees of freedom)");
  if (!(p.inlier_scales > 0.0)) throw std::invalid_argument("inlier_scales > 0");
}

// The step of scan + prior: (H/s^2 + L) delta = -(g/s^2 + L e), e = pose - prior in the perturbation
// coordinates: the Gauss-Newton step of the scan's residuals plus the prior's Mahalanobis term.
Vector6d step_with_prior(const Matrix6d& H, const Vector6d& g, double sigma_m, const Pose3d& pose,
                         const PosePrior& prior) {
  const double inv_var = 1.0 / (sigma_m * sigma_m);
  Vector6d e;
  e.head<3>() = so3_log(pose.rotation() * prior.mean.rotation().conjugate());
  e.tail<3>() = pose.translation() - prior.mean.translation();
  const Vector6d delta = -(H * inv_var + prior.information).ldlt().solve(g * inv_var + prior.information * e);
  return delta.allFinite() ? delta : Vector6d::Zero();
}

// Largest marginal 1-sigma of the translation and rotation blocks of information^-1. An unconstrained
// direction (numerically singular: a bare corridor's axis) reads as kUnconstrained, and only that
// direction: the others keep their own sigma.
void marginal_sigmas(const Matrix6d& information, double& translation_sigma_m, double& rotation_sigma_rad,
                     double& translation_sigma_min_m) {
  constexpr double kUnconstrained = 1e3;
  translation_sigma_m = rotation_sigma_rad = translation_sigma_min_m = kUnconstrained;
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(information);
  if (eig.info() != Eigen::Success || !(eig.eigenvalues()(5) > 0.0)) return;
  Vector6d variances;
  for (int i = 0; i < 6; ++i) {
    const double lambda = eig.eigenvalues()(i);
    variances(i) = lambda > 1e-12 * eig.eigenvalues()(5) ? 1.0 / lambda : kUnconstrained * kUnconstrained;
  }
  const Matrix6d cov = eig.eigenvectors() * variances.asDiagonal() * eig.eigenvectors().transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> rot(cov.topLeftCorner<3, 3>(), Eigen::EigenvaluesOnly);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> trans(cov.bottomRightCorner<3, 3>(), Eigen::EigenvaluesOnly);
  rotation_sigma_rad = std::min(kUnconstrained, std::sqrt(std::max(0.0, rot.eigenvalues()(2))));
  translation_sigma_m = std::min(kUnconstrained, std::sqrt(std::max(0.0, trans.eigenvalues()(2))));
  translation_sigma_min_m = std::min(kUnconstrained, std::sqrt(std::max(0.0, trans.eigenvalues()(0))));
}

}  // namespace

ScanToMapRegistration::ScanToMapRegistration(const RegistrationParams& params)
    : params_(params), pieces_(kSearchPieces, SearchPiece{FeatureMatcher(params.match), {}, 0.0}) {
  validate(params_);
}

void ScanToMapRegistration::search(const FeatureMap& map,
                                   const PerFeatureKind<std::span<const Eigen::Vector3f>>& features,
                                   const Pose3d& pose) {
  const Eigen::Matrix3f R = pose.rotation_matrix().cast<float>();
  const Eigen::Vector3f t = pose.translation().cast<float>();
  // The features of both kinds in one sequence (kFeatureKinds' order), cut into pieces.
  const std::size_t first_kind = features[kFeatureKinds[0]].size();
  const std::size_t total = first_kind + features[kFeatureKinds[1]].size();
  const std::size_t pieces = run_ && total >= kMinFeaturesToSplit ? kSearchPieces : 1;
  auto search_piece = [&](std::size_t p) {
    SearchPiece& piece = pieces_[p];
    piece.matches.clear();
    piece.max_range_m = 0.0;
    for (std::size_t k = total * p / pieces; k < total * (p + 1) / pieces; ++k) {
      const FeatureKind kind = kFeatureKinds[k < first_kind ? 0 : 1];
      const std::size_t i = k < first_kind ? k : k - first_kind;
      const Eigen::Vector3f& point = features[kind][i];
      if (!point.allFinite()) continue;
      // The sensor is at base's origin to within the lidars' lever arm (~0.2 m), plenty to tell
      // which side of a wall a feature at >= 1 m was seen from.
      const Eigen::Vector3f r = R * point;
      const Eigen::Vector3f view = view_direction(-r);
      const auto target = piece.matcher.match(map, kind, r + t, &view);
      if (!target) continue;
      piece.max_range_m = std::max(piece.max_range_m, static_cast<double>(point.norm()));
      piece.matches.push_back({kind, static_cast<int>(i), *target});
    }
  };
  if (pieces == 1) {
    search_piece(0);
  } else {
    run_(pieces, [&](std::size_t begin, std::size_t end) {
      for (std::size_t p = begin; p < end; ++p) search_piece(p);
    });
  }
  matches_.clear();
  max_range_m_ = 0.0;
  for (std::size_t p = 0; p < pieces; ++p) {
    matches_.insert(matches_.end(), pieces_[p].matches.begin(), pieces_[p].matches.end());
    max_range_m_ = std::max(max_range_m_, pieces_[p].max_range_m);
  }
}

RegistrationResult ScanToMapRegistration::align(const FeatureMap& map, std::span<const Eigen::Vector3f> edges_base,
                                                std::span<const Eigen::Vector3f> planars_base,
                                                const Pose3d& initial_T_map_base, const PosePrior* prior) {
  if (!pose_finite(initial_T_map_base)) throw std::invalid_argument("ScanToMapRegistration: initial pose not finite");
  if (prior != nullptr && (!pose_finite(prior->mean) || !prior->information.allFinite())) {
    throw std::invalid_argument("ScanToMapRegistration: prior not finite");
  }
  PerFeatureKind<std::span<const Eigen::Vector3f>> features;
  features[FeatureKind::kEdge] = edges_base;
  features[FeatureKind::kPlanar] = planars_base;
  RegistrationResult result;
  result.T_map_base = initial_T_map_base;
  result.degenerate_directions = 6;
  result.degenerate = true;
  int finite_features = 0;
  for (const FeatureKind kind : kFeatureKinds) {
    for (const auto& p : features[kind]) finite_features += p.allFinite() ? 1 : 0;
  }
  if (map.empty() || finite_features == 0) return result;

  const double inlier_m = params_.inlier_scales * params_.robust_scale_m;
  Pose3d pose = initial_T_map_base;
  bool search_now = true;
  detail::SearchSchedule schedule(params_);
  for (int it = 0; it < params_.max_iterations; ++it) {
    if (search_now) {
      search(map, features, pose);
      ++result.correspondence_searches;
      search_now = false;
      schedule.searched();
    }
    const Eigen::Matrix3d R = pose.rotation_matrix();
    const Eigen::Vector3d& t = pose.translation();
    detail::NormalEquations acc;
    PerFeatureKind<ResidualStats> stats;
    PerFeatureKind<int> matched;
    for (const Match& m : matches_) {
      const Eigen::Vector3d a = R * features[m.kind][static_cast<std::size_t>(m.index)].cast<double>();
      std::array<double, 2> r;
      const double dist_sq = detail::residual_rows(m.target, a + t - m.target.point, r);
      const double dist = std::sqrt(dist_sq);
      const double w = robust_weight(params_.kernel, dist, params_.robust_scale_m);
      for (int k = 0; k < m.target.axis_count; ++k) {
        acc.add_row(a, m.target.axes[static_cast<std::size_t>(k)], r[static_cast<std::size_t>(k)], w);
      }
      acc.weight_sum += w;
      ++matched[m.kind];
      if (dist <= inlier_m) {
        stats[m.kind].sum_sq += dist_sq;
        ++stats[m.kind].inliers;
      }
    }

    result.iterations = it + 1;
    result.edge_matches = matched[FeatureKind::kEdge];
    result.planar_matches = matched[FeatureKind::kPlanar];
    result.edge_rms_m = stats[FeatureKind::kEdge].rms();
    result.planar_rms_m = stats[FeatureKind::kPlanar].rms();
    result.inlier_fraction =
        static_cast<double>(stats[FeatureKind::kEdge].inliers + stats[FeatureKind::kPlanar].inliers) / finite_features;
    result.information = acc.H;
    if (static_cast<int>(matches_.size()) < params_.min_matches) {
      // Too little to stand on: keep the initial pose rather than follow a handful of residuals.
      result.T_map_base = initial_T_map_base;
      result.converged = false;
      result.degenerate = true;
      result.degenerate_directions = 6;
      return result;
    }
    const RemappedStep remapped = solve_remapped(acc.H, acc.g, acc.weight_sum, params_.degeneracy_lever_arm_m,
                                                 params_.degeneracy_eigenvalue);
    result.eigenvalues = remapped.eigenvalues;
    result.eigenvectors = remapped.eigenvectors;
    const double inv_var = 1.0 / (params_.match_sigma_m * params_.match_sigma_m);
    marginal_sigmas(acc.H * inv_var, result.translation_sigma_m, result.rotation_sigma_rad,
                    result.translation_sigma_min_m);
    result.degenerate_directions = remapped.degenerate_directions;
    result.degenerate = remapped.degenerate_directions > 0;
    const Vector6d delta = prior != nullptr ? step_with_prior(acc.H, acc.g, params_.match_sigma_m, pose, *prior)
                                            : remapped.delta;

    const Eigen::Vector3d dtheta = delta.head<3>();
    const Eigen::Vector3d dt = delta.tail<3>();
    pose = Pose3d(so3_exp(dtheta) * pose.rotation(), pose.translation() + dt);
    result.T_map_base = pose;
    const auto next = schedule.after_step(dtheta, dt, max_range_m_);
    if (next == detail::SearchSchedule::Next::kConverged) {
      result.converged = true;
      break;
    }
    search_now = next == detail::SearchSchedule::Next::kSearch;
  }
  return result;
}

}  // namespace armap::registration
