#include "armap/eval/umeyama.hpp"

#include <cmath>
#include <string>

#include <Eigen/SVD>

namespace armap::eval {

namespace {

// Relative size of Sigma's second singular value below which the points count as collinear:
// sigma_2 / sigma_1 ~ (spread across the line / spread along it)^2, so 1e-12 means less than
// a micrometre across per metre along -- noise of double arithmetic, not geometry.
constexpr double kCollinearRatio = 1e-12;

}  // namespace

AlignMode parse_align_mode(const std::string& text) {
  if (text == "none") return AlignMode::kNone;
  if (text == "se3") return AlignMode::kSE3;
  if (text == "sim3") return AlignMode::kSim3;
  throw EvalError("alignment '" + text + "' is not one of none, se3, sim3");
}

const char* align_mode_name(AlignMode mode) {
  switch (mode) {
    case AlignMode::kNone:
      return "none";
    case AlignMode::kSE3:
      return "se3";
    case AlignMode::kSim3:
      return "sim3";
  }
  return "?";
}

Alignment umeyama(std::span<const Eigen::Vector3d> src, std::span<const Eigen::Vector3d> dst, bool with_scale) {
  if (src.size() != dst.size()) {
    throw EvalError("umeyama: " + std::to_string(src.size()) + " source points but " + std::to_string(dst.size()) +
                    " destination points");
  }
  const std::size_t n = src.size();
  if (n < 3) throw EvalError("umeyama: needs at least 3 point pairs, got " + std::to_string(n));
  Eigen::Vector3d mean_src = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_dst = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    if (!src[k].allFinite() || !dst[k].allFinite()) {
      throw EvalError("umeyama: point pair " + std::to_string(k) + " is not finite");
    }
    mean_src += src[k];
    mean_dst += dst[k];
  }
  const double inv_n = 1.0 / static_cast<double>(n);
  mean_src *= inv_n;
  mean_dst *= inv_n;

  // Eq. 38 (covariance of dst and src) and eq. 36 (variance of src).
  Eigen::Matrix3d sigma = Eigen::Matrix3d::Zero();
  double var_src = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector3d s = src[k] - mean_src;
    sigma += (dst[k] - mean_dst) * s.transpose();
    var_src += s.squaredNorm();
  }
  sigma *= inv_n;
  var_src *= inv_n;
  if (!(var_src > 0)) throw EvalError("umeyama: all source points coincide");

  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d d = svd.singularValues();
  if (!(d(1) > kCollinearRatio * d(0))) {
    throw EvalError("umeyama: points are collinear (or the destination collapses to a point); rotation undetermined");
  }
  // Eq. 43: flip the smallest axis when U V^T would be a reflection.
  Eigen::Vector3d s_diag(1.0, 1.0, 1.0);
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) s_diag(2) = -1.0;
  const Eigen::Matrix3d rotation = svd.matrixU() * s_diag.asDiagonal() * svd.matrixV().transpose();
  // Eq. 42.
  const double scale = with_scale ? d.dot(s_diag) / var_src : 1.0;
  if (!(scale > 0) || !std::isfinite(scale)) throw EvalError("umeyama: degenerate scale");
  // Eq. 41.
  const Eigen::Vector3d translation = mean_dst - scale * rotation * mean_src;
  return {Pose3d(rotation, translation), scale};
}

Eigen::Vector3d apply(const Alignment& a, const Eigen::Vector3d& p) {
  return a.scale * (a.T.rotation() * p) + a.T.translation();
}

Pose3d apply(const Alignment& a, const Pose3d& pose) {
  return {a.T.rotation() * pose.rotation(), apply(a, pose.translation())};
}

Alignment align_pairs(std::span<const PosePair> pairs, AlignMode mode) {
  if (mode == AlignMode::kNone) return {};
  std::vector<Eigen::Vector3d> est;
  std::vector<Eigen::Vector3d> ref;
  est.reserve(pairs.size());
  ref.reserve(pairs.size());
  for (const PosePair& p : pairs) {
    est.push_back(p.est.translation());
    ref.push_back(p.ref.translation());
  }
  return umeyama(est, ref, mode == AlignMode::kSim3);
}

std::vector<PosePair> apply_alignment(std::span<const PosePair> pairs, const Alignment& a) {
  std::vector<PosePair> out;
  out.reserve(pairs.size());
  for (const PosePair& p : pairs) out.push_back({p.t_s, apply(a, p.est), p.ref});
  return out;
}

}  // namespace armap::eval
