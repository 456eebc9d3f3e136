#include "armap/registration/scan_to_map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace armap::registration {
namespace {

// Any unit vector perpendicular to d (|d| = 1), chosen away from d's largest axis for conditioning.
Eigen::Vector3d perpendicular(const Eigen::Vector3d& d) {
  const Eigen::Vector3d other = std::abs(d.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return d.cross(other).normalized();
}

struct Accumulator {
  Matrix6d H = Matrix6d::Zero();
  Vector6d g = Vector6d::Zero();
  double weight_sum = 0.0;
  int matches = 0;

  // One scalar residual row: r = n . (p - c), J = [(a x n)^T, n^T] with a = R p_base.
  void add_row(const Eigen::Vector3d& a, const Eigen::Vector3d& n, double r, double w) {
    Vector6d J;
    J.head<3>() = a.cross(n);
    J.tail<3>() = n;
    H.noalias() += (w * J) * J.transpose();
    g.noalias() += (w * r) * J;
  }
};

struct ResidualStats {
  double sum_sq = 0.0;
  int inliers = 0;
  double rms() const { return inliers > 0 ? std::sqrt(sum_sq / inliers) : 0.0; }
};

void validate(const RegistrationParams& p) {
  if (p.max_iterations < 1 || p.max_iterations > 1000) throw std::invalid_argument("max_iterations in [1, 1000]");
  if (p.neighbours < 3 || p.neighbours > 64) throw std::invalid_argument("neighbours in [3, 64]");
  if (!(p.max_correspondence_m > 0.0f)) throw std::invalid_argument("max_correspondence_m > 0");
  if (!(p.robust_scale_m > 0.0)) throw std::invalid_argument("robust_scale_m > 0");
  if (!(p.converged_rotation_rad >= 0.0) || !(p.converged_translation_m >= 0.0)) {
    throw std::invalid_argument("convergence thresholds >= 0");
  }
  if (!(p.degeneracy_eigenvalue >= 0.0)) throw std::invalid_argument("degeneracy_eigenvalue >= 0");
  if (!(p.degeneracy_lever_arm_m > 0.0)) throw std::invalid_argument("degeneracy_lever_arm_m > 0");
  if (!(p.line_eigen_ratio >= 1.0)) throw std::invalid_argument("line_eigen_ratio >= 1");
  if (!(p.plane_max_distance_m > 0.0)) throw std::invalid_argument("plane_max_distance_m > 0");
  if (!(p.search_displacement_m >= 0.0)) throw std::invalid_argument("search_displacement_m >= 0");
  if (p.min_matches < 6) throw std::invalid_argument("min_matches >= 6 (six degrees of freedom)");
  if (!(p.inlier_scales > 0.0)) throw std::invalid_argument("inlier_scales > 0");
}

}  // namespace

ScanToMapRegistration::ScanToMapRegistration(const RegistrationParams& params) : params_(params) {
  validate(params_);
  neighbours_.resize(static_cast<std::size_t>(params_.neighbours));
}

void ScanToMapRegistration::find_edges(const FeatureMap& map, std::span<const Eigen::Vector3f> edges,
                                       const Pose3d& pose) {
  edge_matches_.clear();
  const Eigen::Matrix3f R = pose.rotation_matrix().cast<float>();
  const Eigen::Vector3f t = pose.translation().cast<float>();
  for (std::size_t i = 0; i < edges.size(); ++i) {
    if (!edges[i].allFinite()) continue;
    const Eigen::Vector3f q = R * edges[i] + t;
    const int n = map.nearest_edges(q, params_.neighbours, params_.max_correspondence_m, neighbours_.data());
    if (n < params_.neighbours) continue;  // LOAM: all k neighbours or no match
    const auto line = fit_line(std::span(neighbours_.data(), static_cast<std::size_t>(n)), params_.line_eigen_ratio);
    if (!line) continue;
    max_range_m_ = std::max(max_range_m_, static_cast<double>(edges[i].norm()));
    const Eigen::Vector3d u1 = perpendicular(line->direction);
    edge_matches_.push_back({static_cast<int>(i), line->point, u1, line->direction.cross(u1)});
  }
}

void ScanToMapRegistration::find_planes(const FeatureMap& map, std::span<const Eigen::Vector3f> planars,
                                        const Pose3d& pose) {
  plane_matches_.clear();
  const Eigen::Matrix3f R = pose.rotation_matrix().cast<float>();
  const Eigen::Vector3f t = pose.translation().cast<float>();
  for (std::size_t i = 0; i < planars.size(); ++i) {
    if (!planars[i].allFinite()) continue;
    const Eigen::Vector3f q = R * planars[i] + t;
    const int n = map.nearest_planars(q, params_.neighbours, params_.max_correspondence_m, neighbours_.data());
    if (n < params_.neighbours) continue;
    const auto plane =
        fit_plane(std::span(neighbours_.data(), static_cast<std::size_t>(n)), params_.plane_max_distance_m);
    if (!plane) continue;
    max_range_m_ = std::max(max_range_m_, static_cast<double>(planars[i].norm()));
    plane_matches_.push_back({static_cast<int>(i), plane->point, plane->normal});
  }
}

RegistrationResult ScanToMapRegistration::align(const FeatureMap& map, std::span<const Eigen::Vector3f> edges_base,
                                                std::span<const Eigen::Vector3f> planars_base,
                                                const Pose3d& initial_T_map_base) {
  if (!pose_finite(initial_T_map_base)) throw std::invalid_argument("ScanToMapRegistration: initial pose not finite");
  RegistrationResult result;
  result.T_map_base = initial_T_map_base;
  result.degenerate_directions = 6;
  result.degenerate = true;
  int finite_features = 0;
  for (const auto& p : edges_base) finite_features += p.allFinite() ? 1 : 0;
  for (const auto& p : planars_base) finite_features += p.allFinite() ? 1 : 0;
  if (map.empty() || finite_features == 0) return result;

  const double inlier_m = params_.inlier_scales * params_.robust_scale_m;
  Pose3d pose = initial_T_map_base;
  bool search = true;
  double moved_m = 0.0;  // bound on how far any matched feature moved since the last search
  for (int it = 0; it < params_.max_iterations; ++it) {
    if (search) {
      max_range_m_ = 0.0;
      find_edges(map, edges_base, pose);
      find_planes(map, planars_base, pose);
      ++result.correspondence_searches;
      search = false;
      moved_m = 0.0;
    }
    const Eigen::Matrix3d R = pose.rotation_matrix();
    const Eigen::Vector3d& t = pose.translation();
    Accumulator acc;
    ResidualStats edge_stats, plane_stats;
    for (const EdgeMatch& m : edge_matches_) {
      const Eigen::Vector3d a = R * edges_base[static_cast<std::size_t>(m.index)].cast<double>();
      const Eigen::Vector3d d = a + t - m.point;
      const double r1 = m.u1.dot(d), r2 = m.u2.dot(d);
      const double dist = std::hypot(r1, r2);
      const double w = robust_weight(params_.kernel, dist, params_.robust_scale_m);
      acc.add_row(a, m.u1, r1, w);
      acc.add_row(a, m.u2, r2, w);
      acc.weight_sum += w;
      ++acc.matches;
      if (dist <= inlier_m) {
        edge_stats.sum_sq += dist * dist;
        ++edge_stats.inliers;
      }
    }
    for (const PlaneMatch& m : plane_matches_) {
      const Eigen::Vector3d a = R * planars_base[static_cast<std::size_t>(m.index)].cast<double>();
      const double r = m.normal.dot(a + t - m.point);
      const double w = robust_weight(params_.kernel, std::abs(r), params_.robust_scale_m);
      acc.add_row(a, m.normal, r, w);
      acc.weight_sum += w;
      ++acc.matches;
      if (std::abs(r) <= inlier_m) {
        plane_stats.sum_sq += r * r;
        ++plane_stats.inliers;
      }
    }

    result.iterations = it + 1;
    result.edge_matches = static_cast<int>(edge_matches_.size());
    result.planar_matches = static_cast<int>(plane_matches_.size());
    result.edge_rms_m = edge_stats.rms();
    result.planar_rms_m = plane_stats.rms();
    result.inlier_fraction = static_cast<double>(edge_stats.inliers + plane_stats.inliers) / finite_features;
    result.information = acc.H;
    if (acc.matches < params_.min_matches) {
      // Too little to stand on: keep the prior rather than follow a handful of residuals.
      result.T_map_base = initial_T_map_base;
      result.converged = false;
      result.degenerate = true;
      result.degenerate_directions = 6;
      return result;
    }
    const RemappedStep step =
        solve_remapped(acc.H, acc.g, acc.weight_sum, params_.degeneracy_lever_arm_m, params_.degeneracy_eigenvalue);
    result.eigenvalues = step.eigenvalues;
    result.eigenvectors = step.eigenvectors;
    result.degenerate_directions = step.degenerate_directions;
    result.degenerate = step.degenerate_directions > 0;

    const Eigen::Vector3d dtheta = step.delta.head<3>();
    const Eigen::Vector3d dt = step.delta.tail<3>();
    pose = Pose3d(so3_exp(dtheta) * pose.rotation(), pose.translation() + dt);
    result.T_map_base = pose;
    moved_m += dt.norm() + dtheta.norm() * max_range_m_;
    if (dtheta.norm() < params_.converged_rotation_rad && dt.norm() < params_.converged_translation_m) {
      // Converged on these correspondences. If the features moved far since they were found, the
      // matches at the solution may differ: search there once more, else done.
      if (moved_m <= params_.search_displacement_m) {
        result.converged = true;
        break;
      }
      search = true;
    } else if (moved_m > params_.search_displacement_m) {
      search = true;
    }
  }
  return result;
}

}  // namespace armap::registration
