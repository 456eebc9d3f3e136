#include "armap/gicp/gicp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace armap::gicp {
namespace {

void validate(const GicpParams& p) {
  const auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!positive(p.max_correspondence_distance_m)) throw std::invalid_argument("max_correspondence_distance_m > 0");
  if (p.max_iterations < 1 || p.max_iterations > 1000) throw std::invalid_argument("max_iterations in [1, 1000]");
  if (!(p.converged_rotation_rad >= 0.0) || !(p.converged_translation_m >= 0.0)) {
    throw std::invalid_argument("convergence thresholds >= 0");
  }
  if (!positive(p.robust_scale_m)) throw std::invalid_argument("robust_scale_m > 0");
  if (p.min_correspondences < 6) throw std::invalid_argument("min_correspondences >= 6 (six degrees of freedom)");
  if (!positive(p.inlier_distance_m)) throw std::invalid_argument("inlier_distance_m > 0");
  if (!positive(p.fitness_distance_m)) throw std::invalid_argument("fitness_distance_m > 0");
  if (!(p.lm_initial_lambda >= 0.0) || !std::isfinite(p.lm_initial_lambda)) {
    throw std::invalid_argument("lm_initial_lambda >= 0");
  }
  if (p.lm_max_tries < 1 || p.lm_max_tries > 100) throw std::invalid_argument("lm_max_tries in [1, 100]");
}

// rho(u) of the kernel, u = r^2: its derivative rho'(u) is registration::robust_weight(r), so the
// weighted normal equations below are Gauss-Newton on this cost.
double robust_cost(const std::optional<registration::RobustKernel>& kernel, double u, double scale) {
  if (!kernel) return u;
  switch (*kernel) {
    case registration::RobustKernel::kHuber: {
      const double r = std::sqrt(u);
      return r <= scale ? u : 2.0 * scale * r - scale * scale;
    }
    case registration::RobustKernel::kCauchy:
      return scale * scale * std::log1p(u / (scale * scale));
  }
  return u;
}

// Inverse of the symmetric positive definite 3x3 (a b c; b d e; c e f) by its cofactors.
Eigen::Matrix3d inverse_spd(const Eigen::Matrix3d& m) {
  const double a = m(0, 0), b = m(0, 1), c = m(0, 2), d = m(1, 1), e = m(1, 2), f = m(2, 2);
  const double A = d * f - e * e, B = c * e - b * f, C = b * e - c * d;
  const double inv_det = 1.0 / (a * A + b * B + c * C);
  Eigen::Matrix3d r;
  r(0, 0) = A * inv_det;
  r(0, 1) = r(1, 0) = B * inv_det;
  r(0, 2) = r(2, 0) = C * inv_det;
  r(1, 1) = (a * f - c * c) * inv_det;
  r(1, 2) = r(2, 1) = (b * c - a * e) * inv_det;
  r(2, 2) = (a * d - b * b) * inv_det;
  return r;
}

}  // namespace

// The normal equations of the correspondences at one pose.
struct Gicp::Normal {
  Matrix6d H = Matrix6d::Zero();
  Vector6d b = Vector6d::Zero();
  double cost = 0.0;
  int count = 0;
};

Gicp::Gicp(const GicpParams& params) : params_(params) { validate(params_); }

void Gicp::search(const PreparedCloud& target, const PreparedCloud& source, const Pose3d& T, float max_distance_m) {
  const Eigen::Matrix3f R = T.rotation_matrix().cast<float>();
  const Eigen::Vector3f t = T.translation().cast<float>();
  const float max_sq = max_distance_m * max_distance_m;
  for (std::size_t i = 0; i < source.size(); ++i) {
    const Neighbour n = target.tree.nearest(R * source.points[i] + t, max_sq, match_[i]);
    match_[i] = n.index;
    distance_sq_[i] = n.distance_sq;
  }
}

// In source axes: e = s - R^T (p - t) is R^T (T s - p), and C = C_s + R^T C_t R, so e^T C^-1 e is
// the Mahalanobis distance of the paper's d = T s - p under C_t + R C_s R^T. With J = de/dxi =
// [-[s]x, I] (perturbation in gicp.hpp) the normal equations are H = J^T W J, b = J^T W e.
Gicp::Normal Gicp::linearise(const PreparedCloud& target, const PreparedCloud& source, const Pose3d& T,
                             bool derivatives) const {
  const Eigen::Matrix3d Rt = T.rotation_matrix().transpose();
  const Eigen::Vector3d t = T.translation();
  const double a_s = 1.0 - source.plane_epsilon, a_t = 1.0 - target.plane_epsilon;
  const double eps_sum = source.plane_epsilon + target.plane_epsilon;
  const auto max_sq = static_cast<float>(params_.max_correspondence_distance_m * params_.max_correspondence_distance_m);
  const double scale = params_.robust_scale_m;
  Normal n;
  for (std::size_t i = 0; i < source.size(); ++i) {
    const std::int32_t j = match_[i];
    if (j < 0 || distance_sq_[i] > max_sq) continue;
    const auto u = static_cast<std::size_t>(j);
    const Eigen::Vector3d s = source.points[i].cast<double>();
    const Eigen::Vector3d ns = source.normals[i].cast<double>();
    const Eigen::Vector3d m = Rt * target.normals[u].cast<double>();
    const Eigen::Vector3d e = s - Rt * (target.points[u].cast<double>() - t);
    Eigen::Matrix3d C = 2.0 * Eigen::Matrix3d::Identity();
    C.noalias() -= a_s * ns * ns.transpose();
    C.noalias() -= a_t * m * m.transpose();
    const Eigen::Matrix3d M = inverse_spd(C);
    const Eigen::Vector3d Me = M * e;
    const double d2 = e.dot(Me);
    const double w = params_.kernel ? registration::robust_weight(*params_.kernel, std::sqrt(eps_sum * d2), scale) : 1.0;
    n.cost += robust_cost(params_.kernel, eps_sum * d2, scale) / eps_sum;
    ++n.count;
    if (!derivatives) continue;
    // J^T W J with J = [-S, I], S = [s]x: blocks S^T M S, S M (= -S^T M), M; b = (s x Me, Me).
    Eigen::Matrix3d SM;  // S * M, column k = s x M.col(k)
    for (int k = 0; k < 3; ++k) SM.col(k) = s.cross(M.col(k));
    const Eigen::Matrix3d SMSt = -SM * Eigen::Matrix3d{{0, -s.z(), s.y()}, {s.z(), 0, -s.x()}, {-s.y(), s.x(), 0}};
    n.H.topLeftCorner<3, 3>() += w * SMSt;
    n.H.topRightCorner<3, 3>() += w * SM;
    n.H.bottomRightCorner<3, 3>() += w * M;
    n.b.head<3>() += w * s.cross(Me);
    n.b.tail<3>() += w * Me;
  }
  n.H.bottomLeftCorner<3, 3>() = n.H.topRightCorner<3, 3>().transpose();
  return n;
}

GicpResult Gicp::align(const PreparedCloud& target, const PreparedCloud& source, const Pose3d& initial_T_target_source) {
  if (!pose_finite(initial_T_target_source)) throw std::invalid_argument("Gicp::align: initial pose not finite");
  GicpResult r;
  r.T_target_source = initial_T_target_source;
  r.source_points = static_cast<int>(source.size());
  r.target_points = static_cast<int>(target.size());
  match_.assign(source.size(), -1);
  distance_sq_.assign(source.size(), 0.0f);
  const auto min_points = static_cast<std::size_t>(params_.min_correspondences);
  if (source.size() < min_points || target.size() < min_points) {
    fill_signals(target, source, r);
    r.status = GicpStatus::kTooFewPoints;
    return r;
  }

  Pose3d T = initial_T_target_source;
  double lambda = params_.lm_initial_lambda;
  r.status = GicpStatus::kMaxIterations;
  for (int it = 0; it < params_.max_iterations; ++it) {
    search(target, source, T, static_cast<float>(params_.max_correspondence_distance_m));
    ++r.iterations;
    const Normal n = linearise(target, source, T, true);
    if (n.count < params_.min_correspondences) {
      r.status = GicpStatus::kTooFewCorrespondences;
      break;
    }
    bool accepted = false;
    Vector6d delta = Vector6d::Zero();
    for (int k = 0; k < params_.lm_max_tries && !accepted; ++k) {
      Matrix6d A = n.H;
      A.diagonal() *= 1.0 + lambda;
      delta = -A.ldlt().solve(n.b);
      if (!delta.allFinite()) break;
      const Pose3d candidate = T * Pose3d(so3_exp(delta.head<3>()), delta.tail<3>());
      if (linearise(target, source, candidate, false).cost <= n.cost) {
        T = candidate;
        lambda /= 10.0;
        accepted = true;
      } else {
        lambda = std::max(lambda * 10.0, 1e-6);
      }
    }
    // No damped step lowers the cost: T is a minimum for these correspondences, found at T.
    if (!accepted || (delta.head<3>().norm() < params_.converged_rotation_rad &&
                      delta.tail<3>().norm() < params_.converged_translation_m)) {
      r.status = GicpStatus::kConverged;
      break;
    }
  }
  r.T_target_source = T;
  r.converged = r.status == GicpStatus::kConverged;
  fill_signals(target, source, r);
  return r;
}

GicpResult Gicp::evaluate(const PreparedCloud& target, const PreparedCloud& source, const Pose3d& T_target_source) {
  if (!pose_finite(T_target_source)) throw std::invalid_argument("Gicp::evaluate: pose not finite");
  GicpResult r;
  r.T_target_source = T_target_source;
  r.status = GicpStatus::kEvaluated;
  r.source_points = static_cast<int>(source.size());
  r.target_points = static_cast<int>(target.size());
  match_.assign(source.size(), -1);
  distance_sq_.assign(source.size(), 0.0f);
  fill_signals(target, source, r);
  return r;
}

// The signals at r.T_target_source: one search out to the largest of the three distances, then
// the counts, the fitness and the information of that search's correspondences.
void Gicp::fill_signals(const PreparedCloud& target, const PreparedCloud& source, GicpResult& r) {
  if (target.empty() || source.empty()) return;
  const Pose3d& T = r.T_target_source;
  const double reach = std::max({params_.max_correspondence_distance_m, params_.inlier_distance_m,
                                 params_.fitness_distance_m});
  search(target, source, T, static_cast<float>(reach));
  const auto inlier_sq = static_cast<float>(params_.inlier_distance_m * params_.inlier_distance_m);
  const auto fitness_sq = static_cast<float>(params_.fitness_distance_m * params_.fitness_distance_m);
  const auto corr_sq = static_cast<float>(params_.max_correspondence_distance_m * params_.max_correspondence_distance_m);
  double inlier_sum_sq = 0.0;
  for (std::size_t i = 0; i < source.size(); ++i) {
    if (match_[i] < 0) continue;
    const float d2 = distance_sq_[i];  // compared in float, as the search found it
    r.correspondences += d2 <= corr_sq ? 1 : 0;
    if (d2 <= inlier_sq) {
      ++r.inliers;
      inlier_sum_sq += static_cast<double>(d2);
    }
    if (d2 <= fitness_sq) {
      ++r.fitness_count;
      r.fitness_sum_m2 += static_cast<double>(d2);
    }
  }
  r.inlier_ratio = static_cast<double>(r.inliers) / static_cast<double>(source.size());
  r.inlier_rmse_m = r.inliers > 0 ? std::sqrt(inlier_sum_sq / r.inliers) : 0.0;
  r.fitness_mean_m2 = r.fitness_count > 0 ? r.fitness_sum_m2 / r.fitness_count : 0.0;

  const Normal n = linearise(target, source, T, true);
  r.cost = n.cost;
  r.information = n.H;
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(n.H, Eigen::EigenvaluesOnly);
  if (eig.info() == Eigen::Success) r.information_eigenvalues = eig.eigenvalues();
  r.min_eigenvalue = r.information_eigenvalues(0);

  // Target side: target points brought into the source frame, searched in the source's tree.
  const Pose3d inv = T.inverse();
  const Eigen::Matrix3f Ri = inv.rotation_matrix().cast<float>();
  const Eigen::Vector3f ti = inv.translation().cast<float>();
  int covered = 0;
  for (const Eigen::Vector3f& p : target.points) covered += source.tree.nearest(Ri * p + ti, inlier_sq).index >= 0 ? 1 : 0;
  r.target_overlap = static_cast<double>(covered) / static_cast<double>(target.size());
}

}  // namespace armap::gicp
