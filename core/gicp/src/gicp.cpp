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
  if (p.coarse_stride < 1 || p.coarse_stride > 64) throw std::invalid_argument("coarse_stride in [1, 64]");
  if (!(p.robust_scale_anneal >= 0.0 && p.robust_scale_anneal < 1.0)) {
    throw std::invalid_argument("robust_scale_anneal in [0, 1)");
  }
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
double robust_cost(registration::RobustKernel kernel, double u, double scale) {
  switch (kernel) {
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
  double surrogate = 0.0;  // sum of w d2, the weights of the linearisation
  double cost = 0.0;       // sum of rho(d2) (d2 itself without a kernel); Pass::kResult only
  int count = 0;
};

Gicp::Gicp(const GicpParams& params) : params_(params), scale_m_(params.robust_scale_m) { validate(params_); }

void Gicp::search(const PreparedCloud& target, const PreparedCloud& source, const Pose3d& T, float max_distance_m,
                  std::size_t stride) {
  const Eigen::Matrix3f R = T.rotation_matrix().cast<float>();
  const Eigen::Vector3f t = T.translation().cast<float>();
  const float max_sq = max_distance_m * max_distance_m;
  // In the source tree's leaf order, so a point without a match of its own starts from its
  // predecessor's, which is near (PreparedCloud::nearest: hints never change an answer); every
  // stride-th point of that order (the others keep no match).
  std::int32_t previous = -1;
  const std::span<const std::int32_t> order = source.tree.leaf_order();
  for (std::size_t k = 0; k < order.size(); k += stride) {
    const auto i = static_cast<std::size_t>(order[k]);
    const Neighbour n = target.nearest(R * source.points[i] + t, max_sq, match_[i] >= 0 ? match_[i] : previous);
    match_[i] = n.index;
    distance_sq_[i] = n.distance_sq;
    if (n.index >= 0) previous = n.index;
  }
}

// In target axes, with u = R s: e = u + t - p, M = (C_t + R C_s R^T)^-1 (R C_s R^T from R n_s),
// and for the update R <- so3_exp(w) R, t <- t + v the Jacobian de/d(w, v) = [-[u]x, I], so
// H = J^T W J has blocks [u]x^T M [u]x, [u]x M, M and b = (u x Me, Me).
// kStep: H, b and the IRLS cost sum w d2 at T, the weights kept. kTest: that cost at a candidate T
// with the kept weights and M built with R_covariance, the linearisation's rotation: what the step
// minimises, M and w held as Gauss-Newton holds them (README: "Solver"). kResult: kStep plus the
// robust cost itself.
Gicp::Normal Gicp::linearise(const PreparedCloud& target, const PreparedCloud& source, const Pose3d& T,
                             const Eigen::Matrix3d& R_covariance, Pass pass) {
  const Eigen::Matrix3d R = T.rotation_matrix();
  const Eigen::Vector3d t = T.translation();
  const double a_s = 1.0 - source.plane_epsilon, a_t = 1.0 - target.plane_epsilon;
  const auto max_sq = static_cast<float>(params_.max_correspondence_distance_m * params_.max_correspondence_distance_m);
  Normal n;
  for (std::size_t i = 0; i < source.size(); ++i) {
    const std::int32_t j = match_[i];
    if (j < 0 || distance_sq_[i] > max_sq) continue;
    const auto tj = static_cast<std::size_t>(j);
    const Eigen::Vector3d u = R * source.points[i].cast<double>();
    const Eigen::Vector3d e = u + t - target.points[tj].cast<double>();
    const Eigen::Vector3d ms = R_covariance * source.normals[i].cast<double>();
    const Eigen::Vector3d nt = target.normals[tj].cast<double>();
    Eigen::Matrix3d C = 2.0 * Eigen::Matrix3d::Identity();
    C.noalias() -= a_t * nt * nt.transpose();
    C.noalias() -= a_s * ms * ms.transpose();
    const Eigen::Matrix3d M = inverse_spd(C);
    const Eigen::Vector3d Me = M * e;
    const double d2 = e.dot(Me);
    ++n.count;
    if (pass == Pass::kTest) {
      n.surrogate += static_cast<double>(weight_[i]) * d2;
      continue;
    }
    weight_[i] = static_cast<float>(weight(d2, source, target));
    const double w = weight_[i];
    n.surrogate += w * d2;
    if (pass == Pass::kResult) n.cost += cost_of(d2, source, target);
    Eigen::Matrix3d X;  // [u]x M: column k = u x M.col(k)
    for (int k = 0; k < 3; ++k) X.col(k) = u.cross(M.col(k));
    Eigen::Matrix3d Hrr;  // [u]x^T M [u]x = [u]x X^T: column k = u x X.row(k)
    for (int k = 0; k < 3; ++k) Hrr.col(k) = u.cross(X.row(k).transpose());
    n.H.topLeftCorner<3, 3>() += w * Hrr;
    n.H.topRightCorner<3, 3>() += w * X;
    n.H.bottomRightCorner<3, 3>() += w * M;
    n.b.head<3>() += w * u.cross(Me);
    n.b.tail<3>() += w * Me;
  }
  n.H.bottomLeftCorner<3, 3>() = n.H.topRightCorner<3, 3>().transpose();
  return n;
}

// The robust kernel acts on r = sqrt((eps_s + eps_t) d2): the point-to-plane distance when the
// normals agree. cost_of(d2) = rho(r^2) / (eps_s + eps_t), whose derivative in d2 is weight(d2).
double Gicp::weight(double d2, const PreparedCloud& source, const PreparedCloud& target) const {
  if (!params_.kernel) return 1.0;
  const double eps_sum = source.plane_epsilon + target.plane_epsilon;
  return registration::robust_weight(*params_.kernel, std::sqrt(eps_sum * d2), scale_m_);
}

double Gicp::cost_of(double d2, const PreparedCloud& source, const PreparedCloud& target) const {
  if (!params_.kernel) return d2;
  const double eps_sum = source.plane_epsilon + target.plane_epsilon;
  return robust_cost(*params_.kernel, eps_sum * d2, scale_m_) / eps_sum;
}

GicpResult Gicp::align(const PreparedCloud& target, const PreparedCloud& source, const Pose3d& initial_T_target_source) {
  if (!pose_finite(initial_T_target_source)) throw std::invalid_argument("Gicp::align: initial pose not finite");
  GicpResult r;
  r.T_target_source = initial_T_target_source;
  r.source_points = static_cast<int>(source.size());
  r.target_points = static_cast<int>(target.size());
  match_.assign(source.size(), -1);
  distance_sq_.assign(source.size(), 0.0f);
  weight_.assign(source.size(), 1.0f);
  const auto min_points = static_cast<std::size_t>(params_.min_correspondences);
  if (source.size() < min_points || target.size() < min_points) {
    fill_signals(target, source, r, false);
    r.status = GicpStatus::kTooFewPoints;
    return r;
  }

  optimise(target, source, r);
  r.converged = r.status == GicpStatus::kConverged;
  return r;
}

// Levenberg-Marquardt, one nearest-point search per step (a schedule that searched again only
// once points may have moved 5-50 mm was measured and dropped: README, "What was tried"). The
// kernel's scale starts at the correspondence distance and shrinks by robust_scale_anneal a step to
// robust_scale_m, and until it is there only every coarse_stride-th source point takes part
// (when that leaves kMinCoarsePoints). The run ends when, at the final scale and with every point,
// a step from the pose's own correspondences is below the thresholds.
void Gicp::optimise(const PreparedCloud& target, const PreparedCloud& source, GicpResult& r) {
  Pose3d T = r.T_target_source;
  double lambda = params_.lm_initial_lambda;
  bool searched_at_T = false;
  r.status = GicpStatus::kMaxIterations;
  scale_m_ = params_.robust_scale_anneal > 0.0 ? params_.max_correspondence_distance_m : params_.robust_scale_m;
  const auto coarse = static_cast<std::size_t>(params_.coarse_stride);
  const bool use_coarse = source.size() / coarse >= kMinCoarsePoints;
  for (int it = 0; it < params_.max_iterations; ++it) {
    const bool coarse_step = use_coarse && scale_m_ > params_.robust_scale_m;
    search(target, source, T, static_cast<float>(params_.max_correspondence_distance_m), coarse_step ? coarse : 1);
    searched_at_T = true;
    ++r.iterations;
    const Normal n = linearise(target, source, T, T.rotation_matrix(), Pass::kStep);
    if (n.count < params_.min_correspondences) {
      r.status = GicpStatus::kTooFewCorrespondences;
      break;
    }
    const Step outcome = step(target, source, n, T, lambda);
    const bool final_scale = scale_m_ <= params_.robust_scale_m;
    scale_m_ = std::max(params_.robust_scale_m, scale_m_ * params_.robust_scale_anneal);
    if (outcome == Step::kNoDescent || (outcome == Step::kConverged && final_scale)) {
      r.status = outcome == Step::kConverged ? GicpStatus::kConverged : GicpStatus::kNoDescent;
      break;
    }
    searched_at_T = outcome == Step::kConverged;  // not moved: converged at a wider scale only
  }
  r.T_target_source = T;
  scale_m_ = params_.robust_scale_m;
  fill_signals(target, source, r, searched_at_T);
}

// One Levenberg-Marquardt step on the last search's correspondences: (H + lambda diag(H)) delta =
// -b. A first step below both thresholds is convergence and leaves T where it is (within the
// thresholds of the minimum). Otherwise the step is taken when it lowers the IRLS cost on these
// correspondences (which lowers the robust cost: rho is concave in d2, so rho(u') <= rho(u) +
// w (u' - u)), lambda growing tenfold per refusal.
Gicp::Step Gicp::step(const PreparedCloud& target, const PreparedCloud& source, const Normal& n, Pose3d& T,
                      double& lambda) {
  for (int k = 0; k < params_.lm_max_tries; ++k) {
    Matrix6d A = n.H;
    A.diagonal() *= 1.0 + lambda;
    const Vector6d delta = -A.ldlt().solve(n.b);
    if (!delta.allFinite()) return Step::kNoDescent;
    if (k == 0 && delta.head<3>().norm() < params_.converged_rotation_rad &&
        delta.tail<3>().norm() < params_.converged_translation_m) {
      return Step::kConverged;
    }
    const Pose3d candidate(so3_exp(delta.head<3>()) * T.rotation(), T.translation() + delta.tail<3>());
    if (linearise(target, source, candidate, T.rotation_matrix(), Pass::kTest).surrogate <= n.surrogate) {
      T = candidate;
      lambda /= 10.0;
      return Step::kMoved;
    }
    lambda = std::max(lambda * 10.0, 1e-6);
  }
  return Step::kNoDescent;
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
  weight_.assign(source.size(), 1.0f);
  fill_signals(target, source, r, false);
  return r;
}

// The signals at r.T_target_source: one search out to the largest of the three distances (the
// optimisation's last one when it was at this pose and reached as far), then the counts, the
// fitness and the information of that search's correspondences.
void Gicp::fill_signals(const PreparedCloud& target, const PreparedCloud& source, GicpResult& r, bool searched) {
  if (target.empty() || source.empty()) return;
  const Pose3d& T = r.T_target_source;
  const double reach = std::max({params_.max_correspondence_distance_m, params_.inlier_distance_m,
                                 params_.fitness_distance_m});
  if (!searched || reach > params_.max_correspondence_distance_m) search(target, source, T, static_cast<float>(reach), 1);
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

  const Normal lin = linearise(target, source, T, T.rotation_matrix(), Pass::kResult);
  r.cost = lin.cost;
  // From the solver's target axes to the result's source axes: xi_target = diag(R, R) xi_source.
  Matrix6d B = Matrix6d::Zero();
  B.topLeftCorner<3, 3>() = B.bottomRightCorner<3, 3>() = T.rotation_matrix();
  r.information = B.transpose() * lin.H * B;
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(r.information, Eigen::EigenvaluesOnly);
  if (eig.info() == Eigen::Success) r.information_eigenvalues = eig.eigenvalues();
  r.min_eigenvalue = r.information_eigenvalues(0);

  // Target side: target points brought into the source frame, searched in the source's tree.
  const Pose3d inv = T.inverse();
  const Eigen::Matrix3f Ri = inv.rotation_matrix().cast<float>();
  const Eigen::Vector3f ti = inv.translation().cast<float>();
  // Hints: a source point matched to the target point, else the predecessor's answer.
  std::vector<std::int32_t> hint(target.size(), -1);
  for (std::size_t i = 0; i < source.size(); ++i) {
    if (match_[i] >= 0 && hint[static_cast<std::size_t>(match_[i])] < 0) hint[static_cast<std::size_t>(match_[i])] = static_cast<std::int32_t>(i);
  }
  int covered = 0;
  std::int32_t previous = -1;
  for (const std::int32_t tj : target.tree.leaf_order()) {
    const auto j = static_cast<std::size_t>(tj);
    const Neighbour n = source.nearest(Ri * target.points[j] + ti, inlier_sq, hint[j] >= 0 ? hint[j] : previous);
    if (n.index >= 0) {
      ++covered;
      previous = n.index;
    }
  }
  r.target_overlap = static_cast<double>(covered) / static_cast<double>(target.size());
}

}  // namespace armap::gicp
