#include "armap/registration/mount_registration.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "armap/registration/feature_matcher.hpp"
#include "armap/registration/robust_kernel.hpp"
#include "gauss_newton_rows.hpp"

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
          const Eigen::Vector3f r = R * points[j];  // from the lidar, whose origin is t
          const Eigen::Vector3f view = view_direction(-r);
          const auto target = matcher.match(map, kind, r + t, &view);
          if (!target) continue;
          max_range_m = std::max(max_range_m, static_cast<double>(points[j].norm()));
          matches.push_back({static_cast<int>(i), kind, static_cast<int>(j), *target});
        }
      }
    }
  };

  Pose3d C = initial;
  bool search_now = true;
  detail::SearchSchedule schedule(params);
  for (int it = 0; it < max_iterations; ++it) {
    if (search_now) {
      search(C);
      search_now = false;
      schedule.searched();
    }
    detail::NormalEquations eq;
    double planar_sq = 0.0;
    int planar_inliers = 0;
    const Eigen::Matrix3d R_C = C.rotation_matrix();
    for (const Match& m : matches) {
      const MountObservation& o = observations[static_cast<std::size_t>(m.observation)];
      const Eigen::Vector3d q = features_of(o, m.kind)[static_cast<std::size_t>(m.index)].cast<double>();
      const Eigen::Vector3d a = R_C * q;  // about the base origin
      const Eigen::Vector3d p = o.T_map_base * (a + C.translation());
      const Eigen::Matrix3d R_i_T = o.T_map_base.rotation_matrix().transpose();
      std::array<double, 2> r;
      const double dist_sq = detail::residual_rows(m.target, p - m.target.point, r);
      const double w = robust_weight(params.kernel, std::sqrt(dist_sq), params.robust_scale_m);
      eq.weight_sum += w;
      // The residual axes in base: the correction perturbs the mount there.
      for (int k = 0; k < m.target.axis_count; ++k) {
        eq.add_row(a, R_i_T * m.target.axes[static_cast<std::size_t>(k)], r[static_cast<std::size_t>(k)], w);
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
        solve_remapped(eq.H, eq.g, eq.weight_sum, params.degeneracy_lever_arm_m, params.degeneracy_eigenvalue);
    result.eigenvalues = step.eigenvalues;
    result.degenerate_directions = step.degenerate_directions;
    const Eigen::Vector3d dtheta = step.delta.head<3>();
    const Eigen::Vector3d dt = step.delta.tail<3>();
    C = Pose3d(so3_exp(dtheta) * C.rotation(), C.translation() + dt);
    result.correction = C;
    const auto next = schedule.after_step(dtheta, dt, max_range_m);
    if (next == detail::SearchSchedule::Next::kConverged) {
      result.converged = true;
      break;
    }
    search_now = next == detail::SearchSchedule::Next::kSearch;
  }
  return result;
}

}  // namespace armap::registration
