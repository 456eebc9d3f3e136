#include "armap/loop/surface_agreement.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace armap::loop {
namespace {

struct Pass {
  int matched = 0, wall_points = 0, wall_inliers = 0;
  double sum_sq = 0;
};

// Each point of `from`, moved by T into `to`'s frame, against its nearest point of `to`.
Pass one_way(const gicp::PreparedCloud& to, const gicp::PreparedCloud& from, const Pose3d& T,
             const SurfaceAgreementParams& p) {
  const Eigen::Matrix3f R = T.rotation_matrix().cast<float>();
  const Eigen::Vector3f t = T.translation().cast<float>();
  const float max_sq = static_cast<float>(p.max_distance_m * p.max_distance_m);
  const float agree = static_cast<float>(std::cos(p.normal_agreement_deg * std::numbers::pi / 180.0));
  const float wall_z = static_cast<float>(p.wall_max_normal_z);
  const float inlier = static_cast<float>(p.plane_inlier_m);
  Pass out;
  std::int32_t hint = -1;
  for (const std::int32_t i : from.tree.leaf_order()) {
    const auto k = static_cast<std::size_t>(i);
    const Eigen::Vector3f q = R * from.points[k] + t;
    const Eigen::Vector3f n = R * from.normals[k];
    const bool wall = std::abs(from.normals[k].z()) < wall_z;
    out.wall_points += wall ? 1 : 0;
    const gicp::Neighbour nb = to.nearest(q, max_sq, hint);
    if (nb.index < 0) continue;
    hint = nb.index;
    const Eigen::Vector3f& m = to.normals[static_cast<std::size_t>(nb.index)];
    if (std::abs(m.dot(n)) < agree) continue;
    const float d = m.dot(q - to.points[static_cast<std::size_t>(nb.index)]);
    ++out.matched;
    out.sum_sq += static_cast<double>(d) * static_cast<double>(d);
    if (wall && std::abs(d) <= inlier) ++out.wall_inliers;
  }
  return out;
}

double share(int part, int whole) { return whole > 0 ? static_cast<double>(part) / static_cast<double>(whole) : 0.0; }

}  // namespace

void validate(const SurfaceAgreementParams& p) {
  for (const double v : {p.max_distance_m, p.plane_inlier_m, p.wall_max_normal_z})
    if (!std::isfinite(v) || v <= 0) throw std::invalid_argument("surface agreement: sizes must be finite and > 0");
  if (!(p.normal_agreement_deg > 0 && p.normal_agreement_deg <= 90))
    throw std::invalid_argument("surface agreement: normal_agreement_deg must be in (0, 90]");
}

SurfaceAgreement surface_agreement(const gicp::PreparedCloud& older, const gicp::PreparedCloud& newer,
                                   const Pose3d& T_older_newer, const SurfaceAgreementParams& params) {
  validate(params);
  SurfaceAgreement out;
  if (older.empty() || newer.empty()) return out;
  const Pass fwd = one_way(older, newer, T_older_newer, params);
  const Pass back = one_way(newer, older, T_older_newer.inverse(), params);
  out.matched = fwd.matched;
  out.plane_rmse_m = fwd.matched > 0 ? std::sqrt(fwd.sum_sq / fwd.matched) : 0.0;
  out.wall_points_newer = fwd.wall_points;
  out.wall_inliers_newer = fwd.wall_inliers;
  out.wall_points_older = back.wall_points;
  out.wall_inliers_older = back.wall_inliers;
  out.wall_overlap_newer = share(fwd.wall_inliers, fwd.wall_points);
  out.wall_overlap_older = share(back.wall_inliers, back.wall_points);
  return out;
}

int facing_inliers(const gicp::PreparedCloud& older, const gicp::PreparedCloud& newer, const Pose3d& T_older_newer,
                   const Eigen::Vector3d& direction_older, const SurfaceAgreementParams& params) {
  validate(params);
  if (!(direction_older.norm() > 0)) throw std::invalid_argument("facing_inliers: the direction must not be zero");
  const Eigen::Vector3f u = direction_older.normalized().cast<float>();
  const Eigen::Matrix3f R = T_older_newer.rotation_matrix().cast<float>();
  const Eigen::Vector3f t = T_older_newer.translation().cast<float>();
  const float max_sq = static_cast<float>(params.max_distance_m * params.max_distance_m);
  const float agree = static_cast<float>(std::cos(params.normal_agreement_deg * std::numbers::pi / 180.0));
  const float inlier = static_cast<float>(params.plane_inlier_m);
  int count = 0;
  std::int32_t hint = -1;
  for (const std::int32_t i : newer.tree.leaf_order()) {
    const auto k = static_cast<std::size_t>(i);
    const Eigen::Vector3f n = R * newer.normals[k];
    if (std::abs(n.dot(u)) < 0.5f) continue;
    const Eigen::Vector3f q = R * newer.points[k] + t;
    const gicp::Neighbour nb = older.nearest(q, max_sq, hint);
    if (nb.index < 0) continue;
    hint = nb.index;
    const Eigen::Vector3f& m = older.normals[static_cast<std::size_t>(nb.index)];
    if (std::abs(m.dot(n)) < agree) continue;
    if (std::abs(m.dot(q - older.points[static_cast<std::size_t>(nb.index)])) <= inlier) ++count;
  }
  return count;
}

}  // namespace armap::loop
