#include "armap/registration/mount_registration.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "armap/registration/feature_matcher.hpp"
#include "armap/registration/robust_kernel.hpp"

namespace armap::registration {
namespace {

struct Match {
  int observation;
  FeatureKind kind;
  int index;
  Correspondence target;
};

const std::vector<Eigen::Vector3f>& features_of(const MountObservation& o, FeatureKind kind) {
  return kind == FeatureKind::kEdge ? o.edges_base : o.planars_base;
}

}  // namespace

MountRegistrationResult register_mount(const FeatureMap& map, std::span<const MountObservation> observations,
                                       const Pose3d& initial, const RegistrationParams& params, int max_iterations) {
  MountRegistrationResult result;
  result.correction = initial;
  result.degenerate_directions = 6;
  if (map.empty() || observations.empty()) return result;
  FeatureMatcher matcher(params.match);
  std::vector<Match> matches;
  double max_range_m = 0.0;
  const double inlier_m = params.inlier_scales * params.robust_scale_m;

  auto search = [&](const Pose3d& C) {
    matches.clear();
    max_range_m = 0.0;
    for (std::size_t i = 0; i < observations.size(); ++i) {
      const Pose3d T = observations[i].T_map_base * C;
      const Eigen::Matrix3f R = T.rotation_matrix().cast<float>();
      const Eigen::Vector3f t = T.translation().cast<float>();
      for (const FeatureKind kind : kFeatureKinds) {
        const auto& points = features_of(observations[i], kind);
        for (std::size_t j = 0; j < points.size(); ++j) {
          if (!points[j].allFinite()) continue;
          const auto target = matcher.match(map, kind, R * points[j] + t);
          if (!target) continue;
          max_range_m = std::max(max_range_m, static_cast<double>(points[j].norm()));
          matches.push_back({static_cast<int>(i), kind, static_cast<int>(j), *target});
        }
      }
    }
  };

  Pose3d C = initial;
  bool search_now = true;
  double moved_m = 0.0;
  for (int it = 0; it < max_iterations; ++it) {
    if (search_now) {
      search(C);
      search_now = false;
      moved_m = 0.0;
    }
    Matrix6d H = Matrix6d::Zero();
    Vector6d g = Vector6d::Zero();
    double weight_sum = 0.0;
    double planar_sq = 0.0;
    int planar_inliers = 0;
    const Eigen::Matrix3d R_C = C.rotation_matrix();
    for (const Match& m : matches) {
      const MountObservation& o = observations[static_cast<std::size_t>(m.observation)];
      const Eigen::Vector3d q = features_of(o, m.kind)[static_cast<std::size_t>(m.index)].cast<double>();
      const Eigen::Vector3d a = R_C * q;  // about the base origin
      const Eigen::Vector3d p = o.T_map_base * (a + C.translation());
      const Eigen::Vector3d d = p - m.target.point;
      const Eigen::Matrix3d R_i_T = o.T_map_base.rotation_matrix().transpose();
      double r[2] = {0.0, 0.0};
      double dist_sq = 0.0;
      for (int k = 0; k < m.target.axis_count; ++k) {
        r[k] = m.target.axes[static_cast<std::size_t>(k)].dot(d);
        dist_sq += r[k] * r[k];
      }
      const double w = robust_weight(params.kernel, std::sqrt(dist_sq), params.robust_scale_m);
      weight_sum += w;
      for (int k = 0; k < m.target.axis_count; ++k) {
        const Eigen::Vector3d axis_base = R_i_T * m.target.axes[static_cast<std::size_t>(k)];
        Vector6d J;
        J.head<3>() = a.cross(axis_base);
        J.tail<3>() = axis_base;
        H.noalias() += (w * J) * J.transpose();
        g.noalias() += (w * r[k]) * J;
      }
      if (m.kind == FeatureKind::kPlanar && std::sqrt(dist_sq) <= inlier_m) {
        planar_sq += dist_sq;
        ++planar_inliers;
      }
    }
    result.iterations = it + 1;
    result.matches = static_cast<int>(matches.size());
    result.planar_rms_m = planar_inliers > 0 ? std::sqrt(planar_sq / planar_inliers) : 0.0;
    if (result.matches < params.min_matches) return result;
    const RemappedStep step =
        solve_remapped(H, g, weight_sum, params.degeneracy_lever_arm_m, params.degeneracy_eigenvalue);
    result.eigenvalues = step.eigenvalues;
    result.degenerate_directions = step.degenerate_directions;
    const Eigen::Vector3d dtheta = step.delta.head<3>();
    const Eigen::Vector3d dt = step.delta.tail<3>();
    C = Pose3d(so3_exp(dtheta) * C.rotation(), C.translation() + dt);
    result.correction = C;
    moved_m += dt.norm() + dtheta.norm() * max_range_m;
    if (dtheta.norm() < params.converged_rotation_rad && dt.norm() < params.converged_translation_m) {
      if (moved_m <= params.search_displacement_m) {
        result.converged = true;
        break;
      }
      search_now = true;
    } else if (moved_m > params.search_displacement_m) {
      search_now = true;
    }
  }
  return result;
}

}  // namespace armap::registration
